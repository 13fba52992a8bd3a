"""Offline OpenEXR sequences: `whitecap bake` and its Python API (see README.md here)."""

from whitecap.bake.files import BakeError
from whitecap.bake.options import BakeOptions
from whitecap.bake.run import BakeSummary, bake

__all__ = ["BakeError", "BakeOptions", "BakeSummary", "bake"]
