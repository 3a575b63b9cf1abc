"""One map class: the paper's preset and the vehicle map are the same StabilityMap; its labelled
data reads by dimension name and validates everything; its files are only regular files."""

from __future__ import annotations

import os

import numpy as np
import pytest

import flexlv
from fault_campaign import no_hang
from flexlv import _core
from flexlv.maps.result import StabilityMap
from flexlv.structure.beam import critical_force_points

L1, KR, KS = [0.2, 0.6], [10.0, 3000.0, 1e4], [100.0, 3000.0]
V2 = flexlv.Vehicle(
    [flexlv.Segment(8.0, 2e10, 900.0), flexlv.Segment(12.0, 4e10, 1400.0)],
    [flexlv.Joint(kr=3e9, ks=2e10)],
    [flexlv.PointMass(x=3.0, mass=400.0, inertia=30.0)],
)


@pytest.fixture(scope="module")
def paper():
    return flexlv.stability_map(L1, KR, KS, progress=False)


@pytest.fixture(scope="module")
def vmap():
    return flexlv.vehicle_stability_map(
        V2,
        {"joints[0].kr": np.logspace(8, 11, 4), "point_masses[0].mass": [200.0, 800.0, 1600.0]},
        progress=False,
    )


def test_one_class_for_both_maps(paper, vmap):
    assert type(paper) is type(vmap) is flexlv.StabilityMap
    assert not hasattr(flexlv, "VehicleStabilityMap")
    assert paper.names == ("l1", "kr", "ks") and paper.paper and not vmap.paper
    assert vmap.names == ("joints[0].kr", "point_masses[0].mass")
    for m in (paper, vmap):
        assert m.kind.dtype.kind == "U" and set(np.unique(m.kind)) <= {
            "flutter",
            "divergence",
            "none",
            "failed",
        }
        assert not hasattr(m, "kind_code")
        s = m.summary()
        assert s["points"] == m.thrust.size and sum(s["kinds"].values()) == m.thrust.size


def test_the_paper_preset_gives_the_batch_core_numbers(paper):
    """Same numbers as the beam's batch core (what the paper map has always computed), point by point."""
    g = [a.ravel() for a in np.meshgrid(L1, KR, KS, indexing="ij")]
    ref = critical_force_points(*g, n_modes=8)
    got = paper.p0cr.ravel()
    fin = np.isfinite(ref.p0)
    np.testing.assert_allclose(got[fin], ref.p0[fin], rtol=1e-9, atol=0)
    assert np.all(np.isposinf(got[~fin]) | np.isnan(got[~fin]))
    # and each point is what the single-configuration solve gives
    c = flexlv.JointedBeam(0.6, 3000.0, 3000.0).ritz(8).critical_force()
    assert (
        paper.critical(1, 1, 1).p0 == pytest.approx(c.p0, rel=1e-9) and paper.critical(1, 1, 1).kind == c.kind
    )


def test_the_paper_preset_is_the_vehicle_map_of_the_unit_beam(paper):
    """vehicle_at gives the non-dimensional two-segment vehicle; its critical thrust is the map's
    P0cr within the search tolerance."""
    for idx in [(0, 1, 1), (1, 2, 0)]:
        v = paper.vehicle_at(*idx)
        assert v.length == pytest.approx(1.0) and v.segments[0].length == pytest.approx(L1[idx[0]])
        c = v.critical_thrust()
        assert c.kind == paper.kind[idx]
        assert c.thrust == pytest.approx(paper.thrust[idx], rel=1e-5)


@pytest.mark.parametrize("which", ["paper", "vmap"])
def test_xarray_round_trip_and_transposed(which, request, tmp_path):
    m = request.getfixturevalue(which)
    ds = m.to_xarray()
    back = StabilityMap.from_xarray(ds)
    for name in ("thrust", "kind", "modes", "frequency", "thrust_max", "error"):
        np.testing.assert_array_equal(getattr(back, name), getattr(m, name), err_msg=name)
    # every dimension reversed (modes' "mode" first): the same map, not a scrambled one
    dims = list(ds.dims)
    t = ds.transpose(*reversed(dims))
    assert t["thrust"].dims != ds["thrust"].dims
    again = StabilityMap.from_xarray(t)
    for name in ("thrust", "kind", "modes", "frequency"):
        np.testing.assert_array_equal(getattr(again, name), getattr(m, name), err_msg=name)
    # and through a file
    path = m.save(tmp_path / "m.nc")
    loaded = StabilityMap.load(path)
    np.testing.assert_array_equal(loaded.thrust, m.thrust)
    assert loaded.names == m.names and (loaded.vehicle is None) == (m.vehicle is None)


def _broken(ds, how):
    ds = ds.copy(deep=True)
    if how == "n_monitor > n_modes":
        ds.attrs["n_monitor"] = ds.attrs["n_modes"] + 1
    elif how == "mode 999":
        ds["modes"].values[(0,) * (ds["modes"].ndim)] = 999
    elif how == "NaN frequency at flutter":
        sel = ds["kind"].values == "flutter"
        f = ds["frequency"].values
        f[sel] = np.nan
        ds["frequency"].values = f
    elif how == "NaN kind":
        ds["kind"] = ds["kind"].astype(object)
        k = ds["kind"].values
        k[(0,) * k.ndim] = np.nan
        ds["kind"].values = k
    elif how == "unknown kind":
        k = ds["kind"].values.astype("<U12")
        k[(0,) * k.ndim] = "wobble"
        ds["kind"] = (ds["kind"].dims, k)
    elif how == "kind as codes":
        ds["kind"] = (ds["kind"].dims, np.zeros(ds["kind"].shape, dtype=np.int8))
    elif how == "thrust missing a dimension":
        ds["thrust"] = ds["thrust"].isel({ds["thrust"].dims[0]: 0})
    elif how == "thrust as int":
        ds["thrust"] = ds["thrust"].fillna(0).astype(np.int64)
    elif how == "no parameters":
        del ds.attrs["parameters"]
    return ds


@pytest.mark.parametrize(
    "how",
    [
        "n_monitor > n_modes",
        "mode 999",
        "NaN frequency at flutter",
        "NaN kind",
        "unknown kind",
        "kind as codes",
        "thrust missing a dimension",
        "thrust as int",
        "no parameters",
    ],
)
def test_from_xarray_refuses_what_is_inconsistent(paper, how):
    ds = paper.to_xarray()
    assert (ds["kind"].values == "flutter").any()
    with pytest.raises(ValueError, match="not a valid flexlv stability map"):
        StabilityMap.from_xarray(_broken(ds, how))


def test_from_xarray_needs_a_dataset():
    with pytest.raises(TypeError, match="xarray.Dataset"):
        StabilityMap.from_xarray({"thrust": 1})


def test_load_refuses_a_fifo_and_a_device_without_reading(tmp_path):
    fifo = tmp_path / "map.nc"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):  # not a hang
        no_hang(StabilityMap.load, fifo, timeout=30)
    with pytest.raises(ValueError, match="not a regular file"):
        StabilityMap.load("/dev/zero")


def test_load_refuses_a_file_too_large_and_garbage(tmp_path, monkeypatch):
    from flexlv.maps import result

    p = tmp_path / "big.nc"
    p.write_bytes(b"\0" * 4096)
    monkeypatch.setattr(result, "MAX_MAP_FILE_BYTES", 1024)
    with pytest.raises(ValueError, match="allowed: at most 1024"):
        StabilityMap.load(p)
    monkeypatch.undo()
    with pytest.raises(ValueError, match="not a flexlv stability map"):
        StabilityMap.load(p)


def test_failed_points_are_nan_with_their_reason(monkeypatch):
    from flexlv.maps import grid

    real = grid.critical_force_points

    def failing(l1, kr, ks, **kw):
        out = real(l1, kr, ks, **kw)

        class R:
            p0 = np.where(np.asarray(kr) == 10.0, np.inf, out.p0)
            kind = np.where(np.asarray(kr) == 10.0, _core.CODE_FAILED, out.kind).astype(np.int8)
            mode_a = np.where(np.asarray(kr) == 10.0, 0, out.mode_a).astype(np.int16)
            mode_b = np.where(np.asarray(kr) == 10.0, 0, out.mode_b).astype(np.int16)
            frequency = out.frequency
            error = ["solver gave up" if k == 10.0 else "" for k in kr]

        return R()

    monkeypatch.setattr(grid, "critical_force_points", failing)
    m = flexlv.stability_map(L1, KR, KS, progress=False)
    bad = m.kind == "failed"
    assert bad.sum() == 4 and np.all(np.isnan(m.thrust[bad])) and set(m.error[bad]) == {"solver gave up"}
    assert m.summary()["failed"] == 4 and m.summary()["failure_reasons"] == {"solver gave up": 4}
    with pytest.raises(flexlv.ConvergenceError, match="solver gave up"):
        m.critical(0, 0, 0)
    assert StabilityMap.from_xarray(m.to_xarray()).n_failed == 4
