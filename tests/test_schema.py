"""The outputs named once (whitecap.schema): kernels, host, service and wire read the same table."""

import re
import struct
from pathlib import Path

import whitecap_client.shm as client_shm
import whitecap_client.stream as client_stream

from whitecap import schema
from whitecap.runtime import kernel_dir
from whitecap.server import ring, stream
from whitecap.settings import OUTPUTS


def test_bits_codes_and_components_come_from_one_table():
    assert OUTPUTS == tuple(s.name for s in schema.SPECS)
    assert [s.code for s in schema.SPECS] == list(range(len(OUTPUTS)))
    assert sorted(schema.OUTPUT_BITS.values()) == [1 << i for i in range(len(OUTPUTS))]
    assert schema.CHANNELS == {"height": 1, "displacement": 3, "normal": 3, "jacobian": 1, "foam": 1}
    assert [o["name"] for o in schema.published()] == list(OUTPUTS)


def test_kernels_take_the_bits_from_the_schema_alone():
    defines = schema.kernel_defines()
    assert set(defines) == {"WC_HEIGHT", "WC_DISPLACEMENT", "WC_NORMAL", "WC_JACOBIAN", "WC_FOAM"}
    for source in kernel_dir().glob("*.cl"):
        text = source.read_text()
        assert not any(f"#define {name}" in text for name in defines), source.name


# Every copy of the wire, in documents and in other languages, against whitecap.schema.
REPO = Path(__file__).resolve().parents[1]
C_TYPES = {"char": "char", "uint8_t": "u8", "uint32_t": "u32", "uint64_t": "u64", "double": "f64"}
JS_TYPES = {"Uint8": "u8", "Uint16": "u16", "Uint32": "u32", "BigUint64": "u64", "Float64": "f64"}
DTYPE_WORDS = {"f32": "float32", "f16": "float16"}


def section(text: str, heading: str) -> str:
    """The text under a markdown heading, up to the next heading of any level."""
    start = text.index(heading + "\n") + len(heading)
    following = re.search(r"^#+ ", text[start:], re.M)
    return text[start: start + following.start()] if following else text[start:]


def table_rows(text: str) -> list[list[str]]:
    """The body rows of the markdown tables in text, cells stripped (header and rule rows dropped)."""
    rows = [[c.strip() for c in line.strip().strip("|").split("|")] for line in text.splitlines()
            if line.startswith("|")]
    return [r for r in rows if r[0] != "offset" and not set(r[0]) <= {"-", " "}]


def laid_out(rows: list[list[str]]) -> list[tuple[int, str]]:
    """(offset, type) of rows that hold a field: offsets as written (`+8` within an entry), type given."""
    return [(int(r[0].lstrip("+")), r[1]) for r in rows if re.fullmatch(r"\+?\d+", r[0]) and r[1]]


def layout(fields: schema.Layout) -> list[tuple[int, str]]:
    return [(offset, kind) for offset, _, kind in schema.offsets(fields)]


def size(fields: schema.Layout) -> int:
    return struct.calcsize(schema.struct_format(fields))


def c_struct(header: str, name: str) -> list[tuple[str, str]]:
    """(field, type) of `typedef struct {...} name;` in the wire's names (u32, char[8], ...)."""
    body = re.search(r"typedef struct \{([^{}]*)\} " + name + ";", header).group(1)
    fields = []
    for kind, field, count in re.findall(r"^\s*(\w+) (\w+)(?:\[(\d+)\])?;", body, re.M):
        fields.append((field, C_TYPES[kind] + (f"[{count}]" if count else "")))
    return fields


def code_words(cell: str) -> dict[str, int]:
    """`channel: 0 height, 1 displacement` -> {"height": 0, "displacement": 1}."""
    return {word: int(code) for code, word in re.findall(r"(\d+) (\w+)", cell.split(":", 1)[1])}


def test_documents_headers_and_clients_agree_with_the_schema():
    drift: list[str] = []

    def same(what: str, got: object, want: object) -> None:
        if got != want:
            drift.append(f"{what}: {got!r}, the schema says {want!r}")

    outputs = {s.name: s for s in schema.SPECS}
    components = " or ".join(str(n) for n in sorted(set(schema.CHANNELS.values())))

    protocol = (REPO / "clients/PROTOCOL.md").read_text()
    frame = table_rows(section(protocol, "### Binary frame message (little-endian)"))
    head_rows = [r for r in frame if not r[0].startswith("+")]
    entry_rows = [r for r in frame if r[0].startswith("+")]
    same("clients/PROTOCOL.md frame header", laid_out(head_rows), layout(schema.STREAM_HEADER))
    same("clients/PROTOCOL.md frame entry", laid_out(entry_rows), layout(schema.STREAM_ENTRY))
    same("clients/PROTOCOL.md entry offsets", next(r[0] for r in head_rows if "i" in r[0]),
         f"{size(schema.STREAM_HEADER)} + {size(schema.STREAM_ENTRY)} i")
    same("clients/PROTOCOL.md magic", re.search(r"magic `(\w+)`", head_rows[0][2]).group(1), schema.STREAM_MAGIC.decode())
    same("clients/PROTOCOL.md channel codes", code_words(entry_rows[0][2]), {n: s.code for n, s in outputs.items()})
    same("clients/PROTOCOL.md dtype codes", code_words(entry_rows[3][2]),
         {DTYPE_WORDS[n]: code for n, code in schema.STREAM_DTYPES.items()})
    same("clients/PROTOCOL.md components", re.search(r"\((.*)\)", entry_rows[2][2]).group(1), components)
    same("clients/PROTOCOL.md payload alignment", re.search(r"multiple of (\d+)", entry_rows[6][2]).group(1),
         str(schema.STREAM_ALIGN))
    same("clients/PROTOCOL.md hello", re.search(r'"frame_header_bytes": (\d+)', protocol).group(1),
         str(schema.published_wire()["header_bytes"]))
    listed = re.search(r"^- Channels and their components:(.*?)(?=^- )", protocol, re.M | re.S).group(1)
    same("clients/PROTOCOL.md channels", {n: int(c) for n, c in re.findall(r"`(\w+)` \((\d)", listed)}, schema.CHANNELS)

    shm = (REPO / "clients/SHM.md").read_text()
    for heading, fields in (("## Header (offset 0, 128 bytes)", schema.SHM_HEADER),
                            ("## Channel table (offset 128, entry_count × 40 bytes)", schema.SHM_ENTRY),
                            ("## Slot (at `header_bytes + s × slot_bytes`)", schema.SHM_SLOT)):
        same(f"clients/SHM.md {heading}", laid_out(table_rows(section(shm, heading))), layout(fields))
    same("clients/SHM.md header and entry sizes", re.findall(r"offset (\d+)", shm)[:2] + re.findall(r"(\d+) bytes\)", shm)[:2],
         [str(0), str(size(schema.SHM_HEADER)), str(size(schema.SHM_HEADER)), str(size(schema.SHM_ENTRY))])
    header_rows = table_rows(section(shm, "## Header (offset 0, 128 bytes)"))
    entry = {r[0]: r[2] for r in table_rows(section(shm, "## Channel table (offset 128, entry_count × 40 bytes)"))}
    same("clients/SHM.md magic", re.search(r"magic `(\w+)`", header_rows[0][2]).group(1), schema.SHM_MAGIC.decode())
    same("clients/SHM.md version", re.search(r"version = (\d+)", header_rows[1][2]).group(1), str(schema.SHM_VERSION))
    same("clients/SHM.md flags", {w: 1 << int(b) for b, w in re.findall(r"bit (\d+) = (\w+)", shm)}, schema.SHM_FLAGS)
    same("clients/SHM.md channel names", re.findall(r"`(\w+)`", entry["0"]), list(schema.OUTPUTS))
    same("clients/SHM.md dtype", {w: int(c) for c, w in re.findall(r"(\d+) = (\w+)", entry["20"])},
         {DTYPE_WORDS[n]: code for n, code in schema.SHM_DTYPES.items()})

    header = (REPO / "clients" / "c" / "whitecap_shm.h").read_text()
    for name, fields in (("wc_shm_header", schema.SHM_HEADER), ("wc_shm_entry", schema.SHM_ENTRY),
                         ("wc_shm_slot", schema.SHM_SLOT)):
        same(f"whitecap_shm.h {name}", c_struct(header, name), list(fields))
        same(f"whitecap_shm.h {name} size", re.search(rf"sizeof\({name}\) == (\d+)", header).group(1), str(size(fields)))
    defines = dict(re.findall(r"^#define (WC_SHM_\w+) (\S+)", header, re.M))
    same("whitecap_shm.h constants", {k: defines[k] for k in ("WC_SHM_MAGIC", "WC_SHM_VERSION", "WC_SHM_FLAG_CLOSED",
                                                              "WC_SHM_DTYPE_F32")},
         {"WC_SHM_MAGIC": f'"{schema.SHM_MAGIC.decode()}"', "WC_SHM_VERSION": f"{schema.SHM_VERSION}u",
          "WC_SHM_FLAG_CLOSED": f"{schema.SHM_FLAGS['closed']}u", "WC_SHM_DTYPE_F32": f"{schema.SHM_DTYPES['f32']}u"})
    same("whitecap_shm.h channel names", re.findall(r'"(\w+)"', re.search(r"char name\[12\];(.*)", header).group(1)),
         list(schema.OUTPUTS))

    web = REPO / "clients" / "web" / "js"
    service_js, tiles_js = (web / "service.js").read_text(), (web / "tiles.js").read_text()
    reads = [(JS_TYPES[kind], where) for kind, where in re.findall(r"view\.get(\w+)\(([^,)]+)", service_js)]
    same("service.js frame header reads", {(int(w), k) for k, w in reads if w.isdigit()}
         - set(layout(schema.STREAM_HEADER)), set())
    same("service.js frame entry reads", {(int(w.removeprefix("at").strip(" +") or 0), k) for k, w in reads
                                          if w.startswith("at")}, set(layout(schema.STREAM_ENTRY)))
    for name, text in (("service.js", service_js), ("tiles.js", tiles_js)):
        same(f"{name} channel or code tables (the hello gives them)",
             re.findall(r"'(" + "|".join(schema.OUTPUTS) + r")'|\bWCF1\b", text), [])

    same("whitecap_client frame", (client_stream.MAGIC, client_stream.HEADER.format, client_stream.ENTRY.format,
                                   client_stream.CHANNELS, client_stream.DTYPES),
         (schema.STREAM_MAGIC, schema.struct_format(schema.STREAM_HEADER), schema.struct_format(schema.STREAM_ENTRY),
          schema.OUTPUTS, schema.STREAM_DTYPES))
    offset_of = {name: at for at, name, _ in schema.offsets(schema.SHM_HEADER)}
    same("whitecap_client ring", (client_shm.MAGIC, client_shm.VERSION, client_shm.FLAG_CLOSED, client_shm.HEADER.format,
                                  client_shm.ENTRY.format, client_shm.SLOT.format, client_shm.PUBLISHED_AT,
                                  client_shm.FLAGS_AT),
         (schema.SHM_MAGIC, schema.SHM_VERSION, schema.SHM_FLAGS["closed"], schema.struct_format(schema.SHM_HEADER),
          schema.struct_format(schema.SHM_ENTRY), schema.struct_format(schema.SHM_SLOT), offset_of["published"],
          offset_of["flags"]))

    same("server frame", (stream.MAGIC, stream.FRAME_HEADER.format, stream.ENTRY.format, stream.DTYPE_CODES),
         (schema.STREAM_MAGIC, schema.struct_format(schema.STREAM_HEADER), schema.struct_format(schema.STREAM_ENTRY),
          schema.STREAM_DTYPES))
    for name, dtype, fields in (("HEADER", ring.HEADER, schema.SHM_HEADER), ("ENTRY", ring.ENTRY, schema.SHM_ENTRY),
                                ("SLOT", ring.SLOT, schema.SHM_SLOT)):
        same(f"server ring {name}", ({n: at for n, (_, at) in dtype.fields.items()}, dtype.itemsize),
             ({n: at for at, n, _ in schema.offsets(fields) if n != "reserved"}, size(fields)))
    same("server ring codes", (ring.MAGIC, ring.VERSION, ring.DTYPE_F32, ring.FLAG_CLOSED),
         (schema.SHM_MAGIC, schema.SHM_VERSION, schema.SHM_DTYPES["f32"], schema.SHM_FLAGS["closed"]))
    assert not drift, "\n".join(drift)
