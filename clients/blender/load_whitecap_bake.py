"""Loads a whitecap bake (`whitecap bake --layout blender`) into Blender in one step.

    blender --python load_whitecap_bake.py -- BAKE_DIR [--object NAME]
    python load_whitecap_bake.py BAKE_DIR          (with the bpy module)

Also an add-on (Edit > Preferences > Add-ons > Install from Disk): File > Import > whitecap bake.

One Ocean modifier per cascade, largest patch first, each reading its cascade's folder as its cache;
each later cascade is sampled where the vertex rests, not where the cascades before moved it, so the
surface is whitecap's sum of cascades (a small Geometry Nodes group parks the horizontal displacement
between the modifiers). Without --object the helper adds a grid with a vertex on each texel centre
of the largest cascade. Only Blender and the bake folder are needed, not whitecap.
"""

import json
import math
import struct
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import bpy

bl_info = {
    "name": "whitecap bake",
    "description": "Loads a whitecap bake (--layout blender) as stacked Ocean modifiers",
    "blender": (4, 2, 0),
    "category": "Import-Export",
    "location": "File > Import > whitecap bake",
}

EXR_MAGIC = b"\x76\x2f\x31\x01"
REST, PARKED = "whitecap_rest", "whitecap_parked"  # point attributes of the stacking nodes


@dataclass(frozen=True)
class Cascade:
    folder: Path
    patch: float  # m, this cascade's tile side
    size: int  # samples per side N
    normals: bool
    foam: bool

    @property
    def resolution(self) -> int:
        """Blender filters the cache over about 1/resolution² of the tile; from resolution² = 2N on, the
        filter is at its narrowest (within a texel), wider below."""
        return math.isqrt(2 * self.size - 1) + 1

    @property
    def spatial_size(self) -> int:
        """Blender's Spatial Size is an integer; the modifier's float Size scales it to the patch."""
        return max(1, round(self.patch))


@dataclass(frozen=True)
class Bake:
    cascades: tuple[Cascade, ...]
    first: int  # frame numbers of the files
    last: int
    fps: float


def exr_string_attribute(path: Path, name: str) -> str:
    """A string attribute of a single-part OpenEXR header (the format's spec, "Header")."""
    with path.open("rb") as file:
        data = file.read(1 << 16)
    if data[:4] != EXR_MAGIC:
        raise ValueError(f"{path} is not an OpenEXR file")
    at = 8
    while data[at] != 0:
        key_end = data.index(b"\0", at)
        type_end = data.index(b"\0", key_end + 1)
        (length,) = struct.unpack_from("<i", data, type_end + 1)
        value = data[type_end + 5:type_end + 5 + length]
        if data[at:key_end].decode() == name:
            return value.decode()
        at = type_end + 5 + length
    raise KeyError(f"{path} has no {name} attribute")


def read_bake(folder: Path) -> Bake:
    manifest_path = folder / "manifest.json"
    if not manifest_path.is_file():
        raise ValueError(f"{folder} is not a whitecap bake: no manifest.json")
    manifest = json.loads(manifest_path.read_text())
    options = manifest["parameters"]["bake"]
    if options["layout"] != "blender":
        raise ValueError(f"{folder} was baked with --layout {options['layout']}; Blender reads --layout blender")
    frames = manifest["frame_files"]
    if not frames:
        raise ValueError(f"{folder} holds no finished frame yet")
    numbers = [f["number"] for f in frames]
    names = {file["name"] for file in frames[0]["files"]}
    count = manifest["parameters"]["ocean"]["cascades"] if any("/" in n for n in names) else 1
    cascades = []
    for c in range(count):
        prefix = f"cascade_{c}/" if count > 1 else ""
        first = f"{min(numbers):04d}"
        kinds = {kind for kind in ("disp", "normal", "foam") if f"{prefix}{kind}_{first}.exr" in names}
        described = json.loads(exr_string_attribute(folder / f"{prefix}disp_{first}.exr", "whitecap.parameters"))
        cascade = described["cascade"]
        cascades.append(Cascade(folder / prefix, cascade["patch"], cascade["size"], "normal" in kinds, "foam" in kinds))
    if cascades[0].patch != max(c.patch for c in cascades):
        raise ValueError(f"{folder}: the first cascade is not the largest")
    return Bake(tuple(cascades), min(numbers), max(numbers), options["fps"])


def _mark_cached(modifier: bpy.types.OceanModifier) -> None:
    """Sets the modifier's "cached" flag, which Blender sets only when its own bake job ends (an end
    the bpy module and background runs never reach), so that it reads the folder as its cache.

    The flag is a byte of the modifier's DNA just before geometry_mode, itself before the flag byte
    holding use_normals; both neighbours are found by toggling them, so a changed layout is refused.
    """
    import ctypes

    def snapshot() -> bytes:
        return ctypes.string_at(modifier.as_pointer(), 1536)  # the struct is ~1.4 kB

    def moved(setter: Callable[[], None]) -> list[int]:
        before = snapshot()
        setter()
        after = snapshot()
        return [i for i, (a, b) in enumerate(zip(before, after)) if a != b]

    mode, normals = modifier.geometry_mode, modifier.use_normals
    other = "GENERATE" if mode == "DISPLACE" else "DISPLACE"
    modifier.use_normals, modifier.use_normals = not normals, normals  # clears the flag if it was set
    geometry = moved(lambda: setattr(modifier, "geometry_mode", other))
    modifier.geometry_mode = mode
    flag = moved(lambda: setattr(modifier, "use_normals", not normals))
    modifier.use_normals = normals
    if len(geometry) != 1 or flag != [geometry[0] + 1]:
        raise RuntimeError("this Blender's Ocean modifier is laid out differently; set the cache by hand: bake "
                           "one frame into a scratch folder with the modifier's Bake button, then point its "
                           "cache path at the whitecap folder")
    ctypes.c_ubyte.from_address(modifier.as_pointer() + geometry[0] - 1).value = 1
    if not modifier.is_cached:
        raise RuntimeError("could not mark the Ocean modifier's cache as baked")


def _texel_grid(name: str, cascade: Cascade) -> bpy.types.Object:
    """A grid with a vertex on each texel centre of the cascade: object x = (i + ½)·patch/N − patch/2."""
    n, patch = cascade.size, cascade.patch
    mesh = bpy.data.meshes.new(name)
    step = patch / n
    coordinates = [(-patch / 2 + (i + 0.5) * step, -patch / 2 + (j + 0.5) * step, 0.0)
                   for j in range(n) for i in range(n)]
    faces = [(j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i)
             for j in range(n - 1) for i in range(n - 1)]
    mesh.from_pydata(coordinates, [], faces)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _group(name: str) -> tuple[bpy.types.GeometryNodeTree, bpy.types.NodeSocket, bpy.types.NodeSocket]:
    """A geometry node group with one geometry in and out: the tree, its input and its output socket."""
    tree = bpy.data.node_groups.new(name, "GeometryNodeTree")
    tree.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    return tree, tree.nodes.new("NodeGroupInput").outputs[0], tree.nodes.new("NodeGroupOutput").inputs[0]


def _node(tree: bpy.types.NodeTree, kind: str, **settings: object) -> bpy.types.Node:
    node = tree.nodes.new(kind)
    for key, value in settings.items():
        setattr(node, key, value)
    return node


def _vector_attribute(tree: bpy.types.NodeTree, name: str) -> bpy.types.NodeSocket:
    node = _node(tree, "GeometryNodeInputNamedAttribute", data_type="FLOAT_VECTOR")
    node.inputs["Name"].default_value = name
    return node.outputs["Attribute"]


def _math(tree: bpy.types.NodeTree, operation: str, a: bpy.types.NodeSocket,
          b: bpy.types.NodeSocket) -> bpy.types.NodeSocket:
    node = _node(tree, "ShaderNodeVectorMath", operation=operation)
    tree.links.new(a, node.inputs[0])
    tree.links.new(b, node.inputs[1])
    return node.outputs["Vector"]


def _store(tree: bpy.types.NodeTree, geometry: bpy.types.NodeSocket, name: str,
           value: bpy.types.NodeSocket) -> bpy.types.NodeSocket:
    node = _node(tree, "GeometryNodeStoreNamedAttribute", data_type="FLOAT_VECTOR", domain="POINT")
    node.inputs["Name"].default_value = name
    tree.links.new(geometry, node.inputs["Geometry"])
    tree.links.new(value, node.inputs["Value"])
    return node.outputs["Geometry"]


def _set_position(tree: bpy.types.NodeTree, geometry: bpy.types.NodeSocket,
                  position: bpy.types.NodeSocket) -> bpy.types.NodeSocket:
    node = _node(tree, "GeometryNodeSetPosition")
    tree.links.new(geometry, node.inputs["Geometry"])
    tree.links.new(position, node.inputs["Position"])
    return node.outputs["Geometry"]


def _position(tree: bpy.types.NodeTree) -> bpy.types.NodeSocket:
    return tree.nodes.new("GeometryNodeInputPosition").outputs[0]


def _stacking_groups() -> tuple[bpy.types.NodeTree, bpy.types.NodeTree, bpy.types.NodeTree]:
    """rest: remembers each point's position before the first cascade. park: after a cascade, moves
    the point back over its rest (x, y), keeping what the cascades moved it by, so the next cascade
    samples the rest point. release: adds the parked (x, y) back after the last cascade."""
    rest, source, sink = _group("whitecap rest")
    rest.links.new(_store(rest, source, REST, _position(rest)), sink)

    park, source, sink = _group("whitecap park")
    horizontal = _node(park, "FunctionNodeInputVector", vector=(1.0, 1.0, 0.0)).outputs[0]
    position = _position(park)
    moved = _math(park, "MULTIPLY", _math(park, "SUBTRACT", position, _vector_attribute(park, REST)), horizontal)
    parked = _store(park, source, PARKED, _math(park, "ADD", _vector_attribute(park, PARKED), moved))
    park.links.new(_set_position(park, parked, _math(park, "SUBTRACT", position, moved)), sink)

    release, source, sink = _group("whitecap release")
    back = _math(release, "ADD", _position(release), _vector_attribute(release, PARKED))
    release.links.new(_set_position(release, source, back), sink)
    return rest, park, release


def _nodes_modifier(obj: bpy.types.Object, group: bpy.types.NodeTree) -> None:
    obj.modifiers.new(group.name, "NODES").node_group = group


def add_ocean_modifier(obj: bpy.types.Object, cascade: Cascade, index: int, bake: Bake) -> bpy.types.OceanModifier:
    modifier = obj.modifiers.new(f"whitecap cascade {index}", "OCEAN")
    modifier.geometry_mode = "DISPLACE"
    modifier.filepath = str(cascade.folder)
    modifier.resolution = modifier.viewport_resolution = cascade.resolution
    modifier.spatial_size = cascade.spatial_size
    modifier.size = cascade.patch / cascade.spatial_size
    modifier.choppiness = 1.0  # > 0 so the cached horizontal displacement is added (not scaled)
    modifier.use_normals, modifier.use_foam = cascade.normals, cascade.foam
    if cascade.foam:
        modifier.foam_layer_name = f"foam{index}"
    modifier.frame_start, modifier.frame_end = bake.first, bake.last
    _mark_cached(modifier)  # last: changing a cache setting clears the flag
    return modifier


def load(folder: str | Path, obj: bpy.types.Object | None = None) -> bpy.types.Object:
    """The object (a texel grid of the largest cascade unless one is given) with every cascade stacked."""
    folder = Path(folder).resolve()
    bake = read_bake(folder)
    obj = obj or _texel_grid(f"whitecap {folder.name}", bake.cascades[0])
    stacked = len(bake.cascades) > 1
    rest, park, release = _stacking_groups() if stacked else (None, None, None)
    if stacked:
        _nodes_modifier(obj, rest)
    for index, cascade in enumerate(bake.cascades):
        add_ocean_modifier(obj, cascade, index, bake)
        if stacked and index < len(bake.cascades) - 1:
            _nodes_modifier(obj, park)
    if stacked:
        _nodes_modifier(obj, release)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end, scene.frame_current = bake.first, bake.last, bake.first
    scene.render.fps, scene.render.fps_base = round(bake.fps), round(bake.fps) / bake.fps
    return obj


class ImportWhitecapBake(bpy.types.Operator):
    """Load a whitecap bake folder (--layout blender) as stacked Ocean modifiers"""

    bl_idname = "import_scene.whitecap_bake"
    bl_label = "whitecap bake"
    directory: bpy.props.StringProperty(subtype="DIR_PATH")

    def invoke(self, context: bpy.types.Context, event: bpy.types.Event) -> set[str]:
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context: bpy.types.Context) -> set[str]:
        try:
            load(self.directory)
        except (ValueError, KeyError, OSError, RuntimeError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        return {"FINISHED"}


def _menu(self: bpy.types.Menu, context: bpy.types.Context) -> None:
    self.layout.operator(ImportWhitecapBake.bl_idname, text="whitecap bake (folder)")


def register() -> None:
    bpy.utils.register_class(ImportWhitecapBake)
    bpy.types.TOPBAR_MT_file_import.append(_menu)


def unregister() -> None:
    bpy.types.TOPBAR_MT_file_import.remove(_menu)
    bpy.utils.unregister_class(ImportWhitecapBake)


def main(argv: list[str]) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="load_whitecap_bake.py", description=__doc__.splitlines()[0])
    parser.add_argument("bake_dir", type=Path, help="folder of a `whitecap bake --layout blender`")
    parser.add_argument("--object", help="add the modifiers to this mesh object instead of a new grid")
    args = parser.parse_args(argv)
    try:
        target = None
        if args.object:
            target = bpy.data.objects.get(args.object)
            if target is None or target.type != "MESH":
                raise ValueError(f"--object: no mesh object named {args.object!r}")
        obj = load(args.bake_dir, target)
    except (ValueError, KeyError, OSError, RuntimeError) as error:
        print(f"load_whitecap_bake: error: {error}", file=sys.stderr)
        return 2
    cascades = sum(m.type == "OCEAN" for m in obj.modifiers)
    print(f"load_whitecap_bake: {obj.name}: {cascades} cascade{'s' if cascades > 1 else ''} from {args.bake_dir}")
    return 0


if __name__ == "__main__":
    arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    status = main(arguments)
    if status and bpy.app.background:
        sys.exit(status)
