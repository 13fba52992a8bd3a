"""The README's pictures: a few of the regression suite's views through `whitecap render`'s NumPy renderer
at N = 256, written as PNGs. Usage: python tests/render/gallery.py OUT_FOLDER [--width W --height H]"""

import argparse
import sys
from pathlib import Path

from PIL import Image
from views import SHOTS

from whitecap import Ocean, SeaState
from whitecap.render import Camera, Sun, View
from whitecap.render.numpy_renderer import NumpyRenderer
from whitecap.render.scene import scene_from_ocean

PICTURES = ("b2_3m_sun_behind", "b5_3m_sun_front", "b5_50m_low_sun", "b8_50m_sun_behind", "b5_5km")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=360)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    scenes = {}
    for name in PICTURES:
        shot = SHOTS[name]
        if shot.beaufort not in scenes:
            with Ocean(SeaState(spectrum="pierson-moskowitz", beaufort=shot.beaufort), size=256, cascades=3) as ocean:
                scenes[shot.beaufort] = scene_from_ocean(ocean, 20.0)
        x, y, z, yaw, pitch = shot.camera
        view = View(Camera((x, y, z), yaw, pitch, shot.fov), args.width, args.height, Sun(*shot.sun))
        path = args.out / f"sea_{name}.png"
        Image.fromarray(NumpyRenderer().render(scenes[shot.beaufort], view)).save(path, optimize=True)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
