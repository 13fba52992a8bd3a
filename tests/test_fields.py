import numpy as np
import pytest

from whitecap.fields import FIELDS, PAIRS, Packing, required_fields, spectral_multiplier


@pytest.mark.parametrize(
    "outputs, normals, chop, expected",
    [
        ({"height"}, "spectral", 1.0, ("h",)),
        ({"displacement"}, "spectral", 1.0, ("h", "dx", "dy")),
        ({"normal"}, "spectral", 1.0, ("hx", "hy", "dxx", "dyy", "dxy")),
        ({"normal"}, "spectral", 0.0, ("hx", "hy")),
        ({"normal"}, "finite-difference", 1.0, ("h", "dx", "dy")),
        ({"normal"}, "finite-difference", 0.0, ("h",)),
        ({"jacobian"}, "spectral", 1.0, ("dxx", "dyy", "dxy")),
        ({"foam"}, "finite-difference", 1.0, ("dx", "dy")),
        ({"jacobian"}, "spectral", 0.0, ()),
        ({"height", "displacement", "normal", "jacobian", "foam"}, "spectral", 1.0, tuple(FIELDS)),
    ],
)
def test_only_the_fields_an_output_needs_are_transformed(outputs, normals, chop, expected):
    assert required_fields(frozenset(outputs), normals, chop) == expected


@pytest.mark.parametrize("pair", PAIRS)
def test_plane_weights_give_the_packed_multiplier(pair):
    """M_A + i M_B from Packing.weights over the kernel's basis equals the float64 multipliers."""
    kx, ky = np.meshgrid(np.linspace(-3, 3, 7), np.linspace(-2, 4, 7))
    k = np.hypot(kx, ky)
    inv_k = np.divide(1.0, k, out=np.zeros_like(k), where=k > 0)
    basis = np.stack([np.ones_like(k), kx * inv_k, ky * inv_k, kx, ky, -kx * kx * inv_k, -ky * ky * inv_k,
                      -kx * ky * inv_k])
    w = Packing((pair,)).weights()[0]
    packed = np.tensordot(w[:8], basis, 1) + 1j * np.tensordot(w[8:], basis, 1)
    a, *b = pair
    expected = spectral_multiplier(a, kx, ky) + (1j * spectral_multiplier(b[0], kx, ky) if b else 0.0)
    assert np.allclose(packed, expected, atol=1e-6)
    assert Packing((pair,)).hermitian() == int(len(pair) == 1)


def test_fields_ride_complex_planes_in_fixed_pairs_with_the_height_alone():
    packing = Packing.of(("h", "dx", "dy"))
    assert packing.planes == 2 and packing.hermitian() == 0b01
    slots = packing.slots().tolist()
    assert slots[:3] == [0, 2, 3] and set(slots[3:]) == {-1}
    assert Packing.of(("dxx", "dyy", "dxy")).pairs == (("dxx", "dyy"), ("dxy",))
    assert Packing.of(("h",)).planes == 1 and Packing.of(tuple(FIELDS)).planes == 5
    assert Packing.of(tuple(FIELDS)).hermitian() == 0b10001
