import numpy as np
import pytest
from pydantic import ValidationError

from whitecap import Ocean, SeaState

SEA = SeaState(spectrum="jonswap", wind_speed=10.0, fetch=50e3)


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"size": 100}, "size"),
        ({"size": 8}, "size"),
        ({"size": 8192}, "size"),
        ({"patch": 0.0}, "patch"),
        ({"patch": float("nan")}, "patch"),
        ({"chop": -1.0}, "chop"),
        ({"cascades": 5}, "cascades"),
        ({"seed": -1}, "seed"),
        ({"normals": "sobel"}, "normals"),
        ({"cascade_patches": (100.0, 200.0)}, "cascade_patches"),
    ],
)
def test_bad_settings_name_the_field(kw, field):
    with pytest.raises(ValidationError) as error:
        Ocean(SEA, backend="reference", **kw)
    assert field in str(error.value)


def test_unknown_backend_and_outputs_are_refused():
    with pytest.raises(ValueError, match="backend"):
        Ocean(SEA, backend="cuda")
    o = Ocean(SEA, size=16, backend="reference")
    with pytest.raises(ValueError, match="outputs"):
        o.frame(0.0, ("velocity",))
    with pytest.raises(ValueError, match="t: must be"):
        o.frame(float("nan"))
    with pytest.raises(AttributeError, match="not among the requested outputs"):
        o.frame(0.0, ("height",)).normal


def test_frame_shapes_dtypes_and_axes():
    f = Ocean(SEA, size=32, backend="reference").frame(1.0, ("height", "displacement", "normal", "jacobian", "foam"))
    assert f.height.shape == (32, 32) and f.height.dtype == np.float64
    assert f.displacement.shape == f.normal.shape == (32, 32, 3)
    assert np.array_equal(f.displacement[..., 2], f.height)
    assert f.t == 1.0 and f.index == 0


def test_sampling_at_grid_points_returns_the_tile_and_tiles_periodically():
    o = Ocean(SEA, size=32, patch=320.0, backend="reference")
    f = o.frame(2.0)
    iy, ix = np.meshgrid(np.arange(32), np.arange(32), indexing="ij")
    x, y = ix * 10.0, iy * 10.0
    assert np.allclose(f.sample("height", x, y), f.height)
    assert np.allclose(f.sample("height", x + 320.0 * 7, y - 320.0 * 3), f.height)


def test_cascade_sum_at_world_points_adds_every_cascade():
    o = Ocean(SEA, size=32, patch=500.0, cascades=2, backend="reference")
    f = o.frame(2.0)
    x, y = np.array([12.5, 400.0]), np.array([3.0, 77.0])
    parts = [Ocean(SEA, size=32, patch=500.0, cascades=2, backend="reference").frame(2.0, cascades=(c,))
             for c in (0, 1)]
    assert np.allclose(f.sample("height", x, y), sum(p.sample("height", x, y) for p in parts))


def test_report_figures_are_consistent():
    r = Ocean(SeaState(spectrum="jonswap", hs=3.0, tp=9.0), size=64, patch=1500.0, backend="reference").report()
    assert r.hs_grid == pytest.approx(3.0, rel=1e-12)
    assert r.hs_spectrum == pytest.approx(3.0, rel=1e-6)
    assert 0.0 <= r.missed_energy < 0.5
    assert 0 < r.expected_max_crest < r.height_bound


def test_the_height_bound_holds_for_every_frame():
    o = Ocean(SeaState(spectrum="jonswap", wind_speed=25.0, fetch=200e3), size=32, patch=400.0,
              cascades=2, backend="reference")
    bound = o.report().height_bound
    for t in np.linspace(0.0, 1e5, 9):
        f = o.frame(float(t))
        assert np.abs(sum(c["height"] for c in f.fields.values())).max() <= bound


def test_a_cascade_subset_keeps_the_cascade_indices():
    o = Ocean(SEA, size=16, patch=500.0, cascades=3, backend="reference")
    f = o.frame(1.0, cascades=(2,))
    assert tuple(f.fields) == (2,) and f.demand == {2: frozenset({"height"})}
    assert np.array_equal(f.cascade(2)["height"], o.frame(1.0).cascade(2)["height"])
    assert np.array_equal(f.height, f.cascade(2)["height"])  # one cascade: its outputs by name
    with pytest.raises(KeyError, match="cascade 0 is not in this frame"):
        f.cascade(0)


def test_a_frame_of_several_cascades_names_no_output_alone():
    f = Ocean(SEA, size=16, patch=500.0, cascades=2, backend="reference").frame(1.0, ("height",))
    with pytest.raises(AttributeError, match=r"frame.height is for a frame of one cascade.*frame.cascade\(i\)"):
        f.height
    assert f.sample("height", np.zeros(1), np.zeros(1)).shape == (1,)


def assert_each_cascade_as_alone(backend: str, device: str | None = None, dtype: type | None = None) -> None:
    demand = {0: {"height", "foam"}, 2: {"height"}, 1: {"height", "foam"}}
    settings = {"size": 16, "patch": 500.0, "cascades": 3, "backend": backend, "device": device}
    o = Ocean(SEA, **settings)
    f = o.compute(3.0, demand, index=7, dtype=dtype)
    assert f.index == 7 and f.t == 3.0 and f.demand == {c: frozenset(o) for c, o in demand.items()}
    assert list(f.fields) == [0, 2, 1] and f.patches == o.patches
    for cascade, outputs in demand.items():
        alone = Ocean(SEA, **settings).frame(3.0, tuple(outputs), cascades=(cascade,), index=7)
        for name in outputs:
            expected = alone.cascade(cascade)[name].astype(dtype or alone.cascade(cascade)[name].dtype)
            assert f.cascade(cascade)[name].dtype == expected.dtype
            assert np.array_equal(f.cascade(cascade)[name], expected), (cascade, name)
    assert f.cascade(0)["foam"].any() and not f.cascade(1)["foam"].any()  # cascade 0's tile carries the foam


def test_a_demand_computes_each_cascade_as_asked_alone_in_the_asked_dtype():
    assert_each_cascade_as_alone("reference", dtype=np.float32)


def test_a_demand_gives_each_cascade_the_bits_of_its_outputs_alone_on_opencl(device):
    assert_each_cascade_as_alone("opencl", device)


@pytest.mark.parametrize("demand, field", [({}, "cascades"), ({3: {"height"}}, "cascades"),
                                           ({0: {"height", "salinity"}}, "outputs")])
def test_a_bad_demand_names_the_field(demand, field):
    from whitecap.errors import WhitecapError

    with pytest.raises(WhitecapError) as raised:
        Ocean(SEA, size=16, cascades=3, backend="reference").compute(1.0, demand)
    assert raised.value.field == field
