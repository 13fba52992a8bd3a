"""Sea-state physics: dispersion, spectra, spreading and the SeaState settings model."""

from .state import SeaState

__all__ = ["SeaState"]
