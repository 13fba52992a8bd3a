"""Where the render tests keep their pictures: in the test's own folder, and a copy under SCREENS that
outlives the run for a person to look at."""

import shutil
from pathlib import Path

import numpy as np
from PIL import Image

SCREENS = Path("/tmp/whitecap-screens")


def keep(image: np.ndarray, folder: Path, name: str, screens: Path = SCREENS) -> None:
    """The 8-bit picture as folder/NAME.png and its copy in screens."""
    path = folder / f"{name}.png"
    Image.fromarray(image).save(path)
    screens.mkdir(parents=True, exist_ok=True)
    shutil.copy(path, screens / path.name)
