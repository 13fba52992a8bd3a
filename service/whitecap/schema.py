"""The outputs whitecap computes, named once: each one's components, the bit that asks a kernel for it
and its code on the wire. The kernels get the bits as -D defines (kernel_defines), the host and the
service their layouts, /v1/info and the stream publish them to clients."""

from dataclasses import dataclass


@dataclass(frozen=True)
class OutputSpec:
    name: str
    components: int  # floats per sample: (N, N) or (N, N, components)
    meaning: str

    @property
    def bit(self) -> int:
        """The output's bit in the surface kernel's `outputs` mask (kernels/surface.cl)."""
        return 1 << OUTPUTS.index(self.name)

    @property
    def code(self) -> int:
        """The output's index in the stream's frame entries and the ring's table (clients/PROTOCOL.md)."""
        return OUTPUTS.index(self.name)


SPECS = (
    OutputSpec("height", 1, "h, m"),
    OutputSpec("displacement", 3, "(chop Dx, chop Dy, h), m"),
    OutputSpec("normal", 3, "unit normal of the displaced surface, z up"),
    OutputSpec("jacobian", 1, "Jacobian of the horizontal displacement (this cascade's)"),
    OutputSpec("foam", 1, "whitecap coverage in [0, 1] of the whole surface (cascade 0's tile; others 0)"),
)
OUTPUTS = tuple(spec.name for spec in SPECS)
CHANNELS = {spec.name: spec.components for spec in SPECS}
OUTPUT_BITS = {spec.name: spec.bit for spec in SPECS}


def kernel_defines() -> dict[str, int]:
    """WC_HEIGHT, WC_DISPLACEMENT, ...: the output bits for the kernels."""
    return {f"WC_{spec.name.upper()}": spec.bit for spec in SPECS}


def published() -> list[dict[str, object]]:
    """The outputs as /v1/info and the stream's hello give them to clients."""
    return [{"name": s.name, "components": s.components, "code": s.code, "bit": s.bit, "meaning": s.meaning}
            for s in SPECS]
