import pytest

from whitecap.fields import FIELDS, Packing, required_fields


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


def test_two_fields_ride_each_complex_plane_in_fixed_pairs():
    packing = Packing.of(("h", "dx", "dy"))
    assert packing.planes == 2
    assert packing.codes().tolist() == [[0, 1], [2, 3]]
    slots = packing.slots().tolist()
    assert slots[:4] == [0, 1, 2, 3] and set(slots[4:]) == {-1}
    assert Packing.of(("dxx", "dyy", "dxy")).pairs == (("hy", "dxx"), ("dyy", "dxy"))
    assert Packing.of(("h",)).planes == 1 and Packing.of(tuple(FIELDS)).planes == 4
