"""The compute service: one process computes each timestep once and serves it as tiles, point
queries, a WebSocket stream and a shared-memory ring, all on one shared clock."""

from whitecap.server.app import create_app
from whitecap.server.options import Limits, ServiceOptions

__all__ = ["Limits", "ServiceOptions", "create_app"]
