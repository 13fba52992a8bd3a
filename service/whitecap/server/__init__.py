"""The compute service: one process computes each timestep once and serves it as tiles, point
queries, a WebSocket stream and a shared-memory ring, all on one shared clock.

create_app is imported on first use, so that the parts without the web stack (the service's
process launcher, its options) import without FastAPI."""

from typing import Any

from whitecap.server.options import Limits, ServiceOptions

__all__ = ["Limits", "ServiceOptions", "create_app"]


def __getattr__(name: str) -> Any:
    if name == "create_app":
        from whitecap.server.app import create_app

        return create_app
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
