"""Stability maps: every entry is a single critical_force call; all engines agree."""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import os
import subprocess
import sys

import numpy as np
import pytest

import flexlv
from clusters import local_client
from flexlv.maps import grid as maps

L1 = np.array([0.25, 0.8])
KR = np.logspace(0, 4, 7)
KS = np.logspace(2, 4, 4)


def _assert_same_map(a: flexlv.StabilityMap, b: flexlv.StabilityMap) -> None:
    """Bit-for-bit identical results (NaN/inf included)."""
    for name in ("l1", "kr", "ks", "p0cr", "kind", "modes", "frequency", "thrust_max", "error"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), name
        else:
            assert np.array_equal(x, y), name
    assert (a.n_modes, a.n_monitor) == (b.n_modes, b.n_monitor)


@pytest.fixture(scope="module")
def reference() -> flexlv.StabilityMap:
    """The serial map: one configuration per core call."""
    return flexlv.stability_map(L1, KR, KS, progress=False, chunk_size=1)


def test_shape_axes_and_types(reference):
    m = reference
    assert m.p0cr.shape == (2, 7, 4) == m.kind.shape == m.frequency.shape
    assert m.modes.shape == (2, 7, 4, 2)
    assert np.array_equal(m.l1, L1) and np.array_equal(m.kr, KR) and np.array_equal(m.ks, KS)
    assert np.all(np.isfinite(m.p0cr)) and np.all(m.p0cr > 0)
    assert set(np.unique(m.kind)) <= {"flutter", "divergence"}
    fl = m.kind == "flutter"
    assert np.all(m.modes[..., 1][fl] > m.modes[..., 0][fl])  # a pair of distinct modes meets
    assert np.all(m.frequency[~fl] == 0.0) and np.all(m.frequency[fl] > 0)
    assert sum(m.counts().values()) == m.p0cr.size
    assert "StabilityMap(l1 (2) x kr (7) x ks (4)" in repr(m)


@pytest.mark.parametrize("n_modes", [8, 12])
def test_every_entry_is_a_single_critical_force_call(n_modes):
    rng = np.random.default_rng(3 + n_modes)
    l1 = np.sort(rng.uniform(0.05, 0.95, 3))
    kr = np.sort(10 ** rng.uniform(-1, 5, 5))
    ks = np.sort(10 ** rng.uniform(1, 5, 3))
    m = flexlv.stability_map(l1, kr, ks, n_modes=n_modes, progress=False, chunk_size=7)
    for _ in range(8):
        i, j, k = (int(rng.integers(s)) for s in m.shape)
        c = flexlv.JointedBeam(l1[i], kr[j], ks[k]).ritz(n_modes).critical_force(n_monitor=4)
        assert m.p0cr[i, j, k] == c.p0
        assert m.kind[i, j, k] == c.kind
        assert tuple(m.modes[i, j, k]) == c.modes
        assert m.frequency[i, j, k] == c.frequency
        # a map point keeps omega/omega_1 only (its frequency in rad/s is unknown: NaN)
        known = [f.name for f in dataclasses.fields(c) if f.name != "frequency_rad_s"]
        assert [getattr(m.critical(i, j, k), n) for n in known] == [getattr(c, n) for n in known]


def test_chunking_and_local_executors_agree(reference):
    _assert_same_map(flexlv.stability_map(L1, KR, KS, progress=False), reference)  # one chunk
    _assert_same_map(flexlv.stability_map(L1, KR, KS, progress=False, chunk_size=5), reference)
    with cf.ThreadPoolExecutor(2) as ex:
        _assert_same_map(
            flexlv.stability_map(L1, KR, KS, executor=ex, progress=False, chunk_size=6), reference
        )
    with cf.ProcessPoolExecutor(2) as ex:
        _assert_same_map(
            flexlv.stability_map(L1, KR, KS, executor=ex, progress=False, chunk_size=9), reference
        )


def test_single_thread_core_agrees(reference, tmp_path):
    """RAYON_NUM_THREADS=1 (a truly serial core) in a subprocess gives the same bits."""
    out = tmp_path / "serial.nc"
    code = (
        "import numpy as np, flexlv, sys;"
        f"m = flexlv.stability_map(np.array({L1.tolist()!r}), np.logspace(0, 4, 7), np.logspace(2, 4, 4), progress=False);"
        "m.save(sys.argv[1])"
    )
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    subprocess.run([sys.executable, "-c", code, str(out)], check=True, env=env, timeout=120)
    _assert_same_map(flexlv.StabilityMap.load(out), reference)


def test_dask_local_cluster_agrees(reference):
    with local_client(2, 1, processes=True) as client:
        m = flexlv.stability_map(L1, KR, KS, executor=client.get_executor(), progress=False, chunk_size=8)
        assert len(client.scheduler_info()["workers"]) == 2
    _assert_same_map(m, reference)


def test_save_load_roundtrip(reference, tmp_path):
    p = reference.save(tmp_path / "sub" / "m.nc")
    _assert_same_map(flexlv.StabilityMap.load(p), reference)
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ValueError, match="not a flexlv stability map"):
        flexlv.StabilityMap.load(tmp_path / "other.npz")
    with pytest.raises(ValueError, match="path"):
        flexlv.StabilityMap.load(tmp_path / "missing.nc")


def test_instability_labels_follow_kind_and_modes(reference):
    t = reference.instability
    for idx in np.ndindex(reference.shape):
        a, b = reference.modes[idx]
        if reference.kind[idx] == "divergence":
            assert t[idx] == "divergence"
        else:
            assert t[idx] == (f"flutter {a}-{b}" if b == a + 1 and a <= 3 else "flutter (other)")


def test_convergence_layer(reference):
    conv = reference.convergence(n_modes=12, progress=False)
    assert conv.high.n_modes == 12
    direct = flexlv.stability_map(L1, KR, KS, n_modes=12, progress=False)
    _assert_same_map(conv.high, direct)
    expect = (reference.p0cr - direct.p0cr) / direct.p0cr
    assert np.array_equal(conv.relative_difference, expect)
    nc = conv.not_converged(0.01)
    assert np.array_equal(nc, (np.abs(expect) > 0.01) | (reference.instability != direct.instability))
    s = conv.summary(0.01)
    assert set(s) == {"0.25", "0.8"}
    assert s["0.8"]["not_converged_fraction"] == pytest.approx(nc[1].mean())
    with pytest.raises(ValueError, match="same axes"):
        maps.MapConvergence(low=reference, high=flexlv.stability_map(L1, KR[:3], KS, progress=False))


def test_plots_draw(reference, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = reference.plot()
    assert sum(ax.get_visible() and ax.get_label() != "<colorbar>" for ax in fig.axes) >= 2
    fig.savefig(tmp_path / "a.png", dpi=30)
    assert (tmp_path / "a.png").stat().st_size > 1000
    fig = reference.plot(l1_index=1, style="surface")
    assert fig.axes[0].name == "3d"
    fig = reference.convergence(n_modes=10, progress=False).plot(rtol=0.01)
    assert len([a for a in fig.axes if a.get_visible()]) >= 2
    plt.close("all")
    with pytest.raises(ValueError, match="style"):
        reference.plot(style="bars")
    with pytest.raises(ValueError, match="l1_index"):
        reference.plot(l1_index=5)


def test_frequency_sweep_one_configuration():
    s = flexlv.frequency_sweep(0.2, 3000.0, 3000.0, n_points=50)
    c = flexlv.JointedBeam(0.2, 3000.0, 3000.0).critical_force()
    assert s.critical == c and c.kind == "flutter" and c.modes == (1, 2)
    assert s.p0[-1] == pytest.approx(1.15 * c.p0)
    lam = flexlv.JointedBeam(0.2, 3000.0, 3000.0).roots(8)
    assert np.allclose(s.frequencies[0].real, (lam / lam[0]) ** 2, rtol=1e-10)
    with pytest.raises(ValueError, match="n_points"):
        flexlv.frequency_sweep(0.2, 3000.0, 3000.0, n_points=1)
    with pytest.raises(ValueError, match="p0_max"):
        flexlv.frequency_sweep(0.2, 3000.0, 3000.0, p0_max=-1.0)


def test_fork_process_pool_after_the_parallel_core_ran(reference):
    """rayon's pool does not survive fork(): forked workers build their own pool."""
    import multiprocessing as mp

    flexlv.critical_force_points(L1.repeat(4), np.repeat(10.0, 8), np.repeat(100.0, 8))  # pool up
    with cf.ProcessPoolExecutor(2, mp_context=mp.get_context("fork")) as ex:
        m = flexlv.stability_map(L1, KR, KS, executor=ex, progress=False, chunk_size=9)
    _assert_same_map(m, reference)


def test_figures_stability_on_a_small_grid(tmp_path, monkeypatch):
    """The paper-figure job writes Figs. 4-10 and a summary consistent with direct calls."""
    import matplotlib.pyplot as plt

    from flexlv.study import figures_maps as maps_figures

    monkeypatch.setattr(maps_figures, "PAPER_KR", np.logspace(0, 4, 5))
    monkeypatch.setattr(maps_figures, "PAPER_KS", np.logspace(2, 4, 5))
    real_save = maps_figures._save
    written = []

    def save(fig, path):  # render only the first figure (rendering is slow; the CLI test renders too)
        written.append(path.name)
        if len(written) == 1:
            return real_save(fig, path)
        plt.close(fig)
        return path.name

    monkeypatch.setattr(maps_figures, "_save", save)
    s = maps_figures.figures_stability(tmp_path, progress=False, n_high=10, dpi=30)
    assert s["figures"] == written and (tmp_path / written[0]).stat().st_size > 1000
    assert {f"fig{k}" for k in range(4, 11)} <= {n.split("_")[0] for n in s["figures"]}
    ref = flexlv.stability_map(
        maps_figures.PAPER_L1, np.logspace(0, 4, 5), np.logspace(2, 4, 5), progress=False
    )
    assert s["counts_per_l1"] == {f"{l:g}": ref.counts(i) for i, l in enumerate(ref.l1)}
    case = next(c for c in s["cases"] if c["case"] == "Fig. 6")
    direct = flexlv.JointedBeam(0.8, 200.0, 600.0).critical_force()
    assert case["p0cr"] == direct.p0 and tuple(case["modes"]) == direct.modes
    assert case["p0cr_N10"] == flexlv.JointedBeam(0.8, 200.0, 600.0).critical_force(n_modes=10).p0


def test_figures_stability_writes_the_data_behind_the_figures(tmp_path, monkeypatch):
    """Beside the PNGs: the maps as labelled NetCDF that loads back to the same map."""
    import matplotlib.pyplot as plt
    import xarray as xr

    from flexlv.study import figures_maps as maps_figures

    monkeypatch.setattr(maps_figures, "PAPER_KR", np.logspace(0, 4, 5))
    monkeypatch.setattr(maps_figures, "PAPER_KS", np.logspace(2, 4, 5))
    monkeypatch.setattr(maps_figures, "_save", lambda fig, path: (plt.close(fig), path.name)[1])
    s = maps_figures.figures_stability(tmp_path, progress=False, n_high=10, dpi=30)
    assert "fig7-10_stability_map.nc" in s["data"]
    ds = xr.open_dataset(tmp_path / "fig7-10_stability_map.nc", engine="h5netcdf")
    back = flexlv.StabilityMap.from_xarray(ds.load())
    ref = flexlv.stability_map(
        maps_figures.PAPER_L1, np.logspace(0, 4, 5), np.logspace(2, 4, 5), progress=False
    )
    np.testing.assert_array_equal(back.p0cr, ref.p0cr)
    np.testing.assert_array_equal(back.kind, ref.kind)
    assert ds["thrust"].attrs.get("units") == "EI/L^2"
