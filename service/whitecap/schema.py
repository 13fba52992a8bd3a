"""The outputs whitecap computes, named once: each one's components, the bit that asks a kernel for it
and its code on the wire. The kernels get the bits as -D defines (kernel_defines), the host and the
service their layouts, /v1/info and the stream publish them to clients."""

import struct
from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class OutputSpec:
    name: str
    components: int  # floats per sample: (N, N) or (N, N, components)
    meaning: str
    first_cascade_only: bool = False  # the whole surface's, in cascade 0's tile alone (the engine's others are zeros)

    @property
    def bit(self) -> int:
        """The output's bit in the surface kernel's `outputs` mask (kernels/surface.cl)."""
        return 1 << OUTPUTS.index(self.name)

    @property
    def code(self) -> int:
        """The output's index in the stream's frame entries and the ring's table (clients/PROTOCOL.md)."""
        return OUTPUTS.index(self.name)

    @property
    def exr_channels(self) -> tuple[str, ...]:
        """Its channels in a whitecap-layout EXR file, one per component: `height`, `normal.X`, ..."""
        if self.components == 1:
            return (self.name,)
        return tuple(f"{self.name}.{axis}" for axis in "XYZW"[:self.components])


SPECS = (
    OutputSpec("height", 1, "h, m"),
    OutputSpec("displacement", 3, "(chop Dx, chop Dy, h), m"),
    OutputSpec("normal", 3, "unit normal of the displaced surface, z up"),
    OutputSpec("jacobian", 1, "Jacobian of the horizontal displacement (this cascade's)"),
    OutputSpec("foam", 1, "whitecap coverage in [0, 1] of the whole surface (cascade 0's tile alone)", True),
)
OUTPUTS = tuple(spec.name for spec in SPECS)
CHANNELS = {spec.name: spec.components for spec in SPECS}
OUTPUT_BITS = {spec.name: spec.bit for spec in SPECS}
EXR_CHANNELS = {spec.name: spec.exr_channels for spec in SPECS}
FIRST_CASCADE_ONLY = frozenset(spec.name for spec in SPECS if spec.first_cascade_only)


def cascade_outputs(outputs: tuple[str, ...], cascade: int) -> tuple[str, ...]:
    """Those of the outputs that cascade holds: all in cascade 0, none of the first cascade's alone elsewhere."""
    return outputs if cascade == 0 else tuple(name for name in outputs if name not in FIRST_CASCADE_ONLY)


def cascade_entries(outputs: tuple[str, ...], cascades: Iterable[int]) -> tuple[tuple[int, str], ...]:
    """(cascade, output) of every array the cascades hold of the outputs, cascade by cascade."""
    return tuple((c, name) for c in cascades for name in cascade_outputs(outputs, c))


def kernel_defines() -> dict[str, int]:
    """WC_HEIGHT, WC_DISPLACEMENT, ...: the output bits for the kernels."""
    return {f"WC_{spec.name.upper()}": spec.bit for spec in SPECS}


def published() -> list[dict[str, object]]:
    """The outputs as /v1/info and the stream's hello give them to clients."""
    return [{"name": s.name, "components": s.components, "code": s.code, "bit": s.bit, "meaning": s.meaning,
             "exr_channels": list(s.exr_channels), "first_cascade_only": s.first_cascade_only} for s in SPECS]


# The wire (clients/PROTOCOL.md, clients/SHM.md): magic, codes and layouts, little-endian, each layout a
# sequence of (field, type) in the documents' own type names, packed in order.
WIRE_TYPES = {"u8": "B", "u16": "H", "u32": "I", "u64": "Q", "f64": "d", "char": "s"}

STREAM_MAGIC = b"WCF1"
STREAM_DTYPES = {"f32": 0, "f16": 1}
STREAM_ALIGN = 8  # every payload offset of a frame message is a multiple of this
STREAM_HEADER = (("magic", "char[4]"), ("header_bytes", "u16"), ("entries", "u16"), ("frame", "u64"), ("t", "f64"),
                 ("sea_version", "u32"), ("lod", "u8"), ("zero", "u8[3]"))
STREAM_ENTRY = (("channel", "u8"), ("cascade", "u8"), ("components", "u8"), ("dtype", "u8"), ("width", "u16"),
                ("height", "u16"), ("offset", "u32"), ("bytes", "u32"))

SHM_MAGIC = b"WHITECAP"
SHM_VERSION = 1
SHM_DTYPES = {"f32": 1}
SHM_FLAGS = {"closed": 1}
SHM_HEADER = (("magic", "char[8]"), ("version", "u32"), ("header_bytes", "u32"), ("slot_count", "u32"),
              ("entry_count", "u32"), ("size", "u32"), ("cascade_count", "u32"), ("slot_bytes", "u64"),
              ("published", "u64"), ("sea_version", "u32"), ("flags", "u32"), ("patches", "f64[4]"),
              ("writer_pid", "u32"), ("reserved", "u8[36]"))
SHM_ENTRY = (("name", "char[12]"), ("cascade", "u32"), ("components", "u32"), ("dtype", "u32"), ("offset", "u64"),
             ("nbytes", "u64"))
SHM_SLOT = (("seq", "u64"), ("frame", "u64"), ("t", "f64"), ("sea_version", "u32"), ("checksum", "u32"),
            ("wall_time", "f64"), ("reserved", "u8[24]"))

Layout = tuple[tuple[str, str], ...]
PADDING = ("zero", "reserved")  # fields that carry no value


@dataclass(frozen=True)
class WireField:
    """One field of a layout, parsed once: `f64[4]` is base f64, shape (4,); `char[8]` is base char, shape (8,)."""
    name: str
    base: str
    shape: tuple[int, ...]
    offset: int

    @property
    def count(self) -> int:
        return self.shape[0] if self.shape else 1

    @property
    def nbytes(self) -> int:
        return self.count * (1 if self.base == "char" else struct.calcsize(WIRE_TYPES[self.base]))

    @property
    def padding(self) -> bool:
        return self.name in PADDING


def fields(layout: Layout) -> tuple[WireField, ...]:
    """The layout's fields at their offsets, packed in order without padding between them."""
    out: list[WireField] = []
    at = 0
    for name, kind in layout:
        base, _, bracket = kind.partition("[")
        field = WireField(name, base, (int(bracket.rstrip("]")),) if bracket else (), at)
        out.append(field)
        at += field.nbytes
    return tuple(out)


def offsets(layout: Layout) -> list[tuple[int, str, str]]:
    """(offset, field, type) of each field, packed in order without padding."""
    return [(field.offset, name, kind) for field, (name, kind) in zip(fields(layout), layout)]


def struct_format(layout: Layout) -> str:
    """The layout as a little-endian `struct` format; fields named zero or reserved are padding."""
    parts = []
    for field in fields(layout):
        code = "x" if field.padding else WIRE_TYPES[field.base]
        parts.append(f"{field.count}{code}" if field.count > 1 or field.base == "char" else code)
    return "<" + "".join(parts)


def size(layout: Layout) -> int:
    """The layout's bytes."""
    return sum(field.nbytes for field in fields(layout))


def published_wire() -> dict[str, object]:
    """The stream's codes, as the hello gives them to clients (channel codes are published())."""
    return {"magic": STREAM_MAGIC.decode(), "dtypes": dict(STREAM_DTYPES), "align": STREAM_ALIGN,
            "header_bytes": size(STREAM_HEADER), "entry_bytes": size(STREAM_ENTRY)}
