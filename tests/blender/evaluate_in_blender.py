"""Run by a Python with bpy (tests/blender): loads a bake with clients/blender/load_whitecap_bake.py and
saves each vertex's rest and evaluated position at one frame.

    python evaluate_in_blender.py HELPER BAKE_DIR FRAME OUT.npz stacked|each
stacked: the helper's object, every cascade stacked; each: one object per cascade, that cascade alone
(on the same texel grid), to compare the stack with the sum of its parts.
"""

import importlib.util
import sys

import bpy
import numpy as np


def positions(obj: bpy.types.Object, evaluated: bool) -> np.ndarray:
    source = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()) if evaluated else obj
    mesh = source.to_mesh() if evaluated else source.data
    found = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", found)
    if evaluated:
        source.to_mesh_clear()
    return found.reshape(-1, 3)


def main(helper_path: str, folder: str, frame: int, out: str, mode: str) -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    spec = importlib.util.spec_from_file_location("load_whitecap_bake", helper_path)
    helper = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(helper)
    if mode == "stacked":
        objects = [helper.load(folder)]
    else:
        bake = helper.read_bake(helper.Path(folder))
        objects = []
        for index, cascade in enumerate(bake.cascades):
            obj = helper._texel_grid(f"cascade {index}", bake.cascades[0])
            helper.add_ocean_modifier(obj, cascade, index, bake)
            objects.append(obj)
    bpy.context.scene.frame_set(frame)
    rest = positions(objects[0], evaluated=False)
    moved = np.stack([positions(obj, evaluated=True) for obj in objects])
    modifiers = [m.type for m in objects[0].modifiers]
    np.savez(out, rest=rest, moved=moved, modifiers=np.array(modifiers),
             spatial_size=np.array([m.spatial_size for o in objects for m in o.modifiers if m.type == "OCEAN"]),
             size=np.array([m.size for o in objects for m in o.modifiers if m.type == "OCEAN"]),
             resolution=np.array([m.resolution for o in objects for m in o.modifiers if m.type == "OCEAN"]))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5])
