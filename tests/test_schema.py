"""The outputs named once (whitecap.schema): kernels, host, service and wire read the same table."""

from whitecap import schema
from whitecap.settings import OUTPUTS
from whitecap.runtime import kernel_dir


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
