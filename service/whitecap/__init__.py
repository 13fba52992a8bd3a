"""whitecap: a Tessendorf FFT ocean on OpenCL, checked against a float64 NumPy reference."""

from whitecap.ocean import Frame, Ocean
from whitecap.sea import SeaState
from whitecap.settings import FoamSettings, OceanSettings

__all__ = ["Frame", "FoamSettings", "Ocean", "OceanSettings", "SeaState"]
__version__ = "0.1.0"
