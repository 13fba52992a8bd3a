"""whitecap render: one still of the sea through a renderer plugin (default: the NumPy one), from tiles
computed in-process or fetched from a running service."""

import argparse
import math
import os
import tempfile
from pathlib import Path

from whitecap.config import add_config_options, config_from_args
from whitecap.errors import WhitecapError
from whitecap.render.base import View
from whitecap.render.camera import MAX_ALTITUDE, Camera
from whitecap.render.registry import available, load_renderer
from whitecap.render.scene import Scene, scene_from_ocean
from whitecap.render.sky import Sun


def configure(parser: argparse.ArgumentParser) -> None:
    add_config_options(parser)
    group = parser.add_argument_group("render")
    group.add_argument("--out", type=Path, required=True, metavar="FILE", help="PNG file to write")
    group.add_argument("--time", type=float, default=10.0, metavar="S", help="sim time, s (default 10)")
    group.add_argument("--camera", default="0,0,30", metavar="X,Y,Z", help="eye x,y,z in m (default 0,0,30)")
    group.add_argument("--look", default="0,-12", metavar="YAW,PITCH", help="yaw,pitch in degrees (default 0,-12)")
    group.add_argument("--fov", type=float, default=60.0, metavar="DEG",
                       help="vertical field of view, degrees (default 60)")
    group.add_argument("--sun", default="25,0", metavar="EL,AZ", help="sun elevation,azimuth in degrees (default 25,0)")
    group.add_argument("--width", type=int, default=1280, metavar="PX", help="image width, pixels (default 1280)")
    group.add_argument("--height", type=int, default=720, metavar="PX", help="image height, pixels (default 720)")
    group.add_argument("--renderer", default="numpy", metavar="NAME",
                       help=f"renderer plugin (here: {', '.join(sorted(available()))})")
    group.add_argument("--service", metavar="URL", help="take the tiles from this running service instead")
    group.add_argument("--device", help="OpenCL device for in-process tiles (see `whitecap info`)")


def numbers(text: str, count: int, field: str) -> tuple[float, ...]:
    try:
        values = tuple(float(part) for part in text.split(","))
    except ValueError:
        values = ()
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise WhitecapError(field, f"expected {count} comma-separated finite numbers, got {text!r}")
    return values


def view_from_args(args: argparse.Namespace) -> View:
    if not (16 <= args.width <= 4096 and 16 <= args.height <= 4096):
        raise WhitecapError("width and height", f"must be in [16, 4096] pixels, got {args.width}x{args.height}")
    x, y, z = numbers(args.camera, 3, "camera")
    if not -10.0 <= z <= MAX_ALTITUDE:
        raise WhitecapError("camera", f"altitude must be in [-10, {MAX_ALTITUDE:g}] m, got {z:g}")
    yaw, pitch = numbers(args.look, 2, "look")
    elevation, azimuth = numbers(args.sun, 2, "sun")
    if not -90.0 <= elevation <= 90.0:
        raise WhitecapError("sun", f"elevation must be in [-90, 90] degrees, got {elevation:g}")
    if not math.isfinite(args.time):
        raise WhitecapError("time", f"must be a finite number of seconds, got {args.time}")
    camera = Camera((x, y, z), yaw, pitch, args.fov, args.width / args.height)
    return View(camera, args.width, args.height, Sun(elevation, azimuth))


def scene_from_args(args: argparse.Namespace) -> Scene:
    if args.service:
        from whitecap.render.remote import scene_from_service

        return scene_from_service(args.service, args.time)
    from whitecap.ocean import Ocean

    config = config_from_args(args)
    with Ocean.from_settings(config.sea, config.ocean, device=args.device) as ocean:
        return scene_from_ocean(ocean, args.time)


def write_png(image, path: Path) -> None:
    """Whole or not at all: a temporary file in the same folder, renamed over the target."""
    from PIL import Image

    handle, temporary = tempfile.mkstemp(suffix=".png", dir=path.resolve().parent)
    try:
        with os.fdopen(handle, "wb") as out:
            Image.fromarray(image).save(out, format="PNG")
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def run(args: argparse.Namespace) -> int:
    if args.out.suffix.lower() != ".png":
        raise WhitecapError("out", f"must name a .png file, got {args.out}")
    if not args.out.resolve().parent.is_dir():
        raise WhitecapError("out", f"folder {args.out.resolve().parent} does not exist")
    view = view_from_args(args)
    renderer = load_renderer(args.renderer)
    image = renderer.render(scene_from_args(args), view)
    write_png(image, args.out)
    print(f"wrote {args.out.resolve()}: {view.width}x{view.height}, t={args.time:g} s, renderer {renderer.name}")
    return 0
