"""The fault campaign of the structural stages: every entry point, every parameter, hostile values.

Each test feeds one parameter a generated bad value (NaN, ±inf, huge, tiny, zero, negative,
strings, numeric strings, complex, booleans, None, containers, wrong shapes) while the others
keep valid values, and accepts only a finite, sane result or a ValueError/TypeError naming the
parameter (see tests/fault_campaign.py). A stability outcome "none" (p0 = inf, the searched range
recorded) is the one documented infinite value.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import flexlv
from fault_campaign import assert_finite, bad_arrays, bad_counts, bad_values, call
from flexlv import _core
from flexlv.maps import grid
from flexlv.oracle.fem import FiniteElementBeam
from flexlv.study import cli

PAPER = dict(l1=0.2, kr=3000.0, ks=3000.0)
BEAM = flexlv.JointedBeam(**PAPER)
MODEL = BEAM.ritz(8)
FE = FiniteElementBeam(0.2, 3000.0, 3000.0, n_elements=16)
SMALL_MAP = flexlv.stability_map([0.2], [10.0, 3000.0], [100.0, 3000.0], progress=False)


def _none_is_documented(c) -> bool:
    """The outcome "none": p0 = inf with every other field finite."""
    if getattr(c, "kind", None) != "none":
        return False
    assert c.p0 == math.inf and math.isfinite(c.p0_max) and c.p0_max > 0
    assert c.modes == (0, 0) and c.frequency == 0.0
    return True


def check_critical(c) -> None:
    assert c.kind in ("flutter", "divergence", "none")
    if isinstance(c, flexlv.CriticalThrust) and math.isnan(c.frequency_rad_s):
        # a map point keeps omega/omega_1 only: its frequency in rad/s is documented unknown
        c = flexlv.CriticalThrust(
            **{**{f.name: getattr(c, f.name) for f in dataclasses.fields(c)}, "frequency_rad_s": 0.0}
        )
    assert_finite(c, allow_inf=_none_is_documented)
    if c.kind != "none":
        assert 0.0 < c.p0 <= c.p0_max


def check_convergence(conv) -> None:
    for r in conv.results:
        check_critical(r)


def check_batch(b) -> None:
    assert set(b.kind.tolist()) <= set(dict(_core.OUTCOMES))
    found = (b.kind == _core.CODE_FLUTTER) | (b.kind == _core.CODE_DIVERGENCE)
    assert np.all(np.isfinite(b.p0[found])) and np.all(np.isposinf(b.p0[~found]))
    assert np.all(np.isfinite(b.frequency))


def check_map(m) -> None:
    assert set(m.kind.ravel().tolist()) <= set(dict(_core.OUTCOMES).values())
    found = (m.kind == "flutter") | (m.kind == "divergence")
    assert np.all(np.isfinite(m.frequency[found])) and np.all(np.isfinite(m.thrust[found]))


# ----------------------------------------------------------------------------------------------
# JointedBeam and its methods
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["l1", "kr", "ks"])
@given(v=bad_values())
def test_jointed_beam(name, v):
    call("JointedBeam", flexlv.JointedBeam, name, dict(PAPER), v)


@given(v=bad_counts())
def test_jointed_beam_roots(v):
    call("JointedBeam.roots", BEAM.roots, "n", {}, v)


@given(v=bad_counts())
def test_jointed_beam_modes(v):
    call("JointedBeam.modes", BEAM.modes, "n", {}, v)


@given(v=bad_counts())
def test_jointed_beam_ritz(v):
    call("JointedBeam.ritz", BEAM.ritz, "n_modes", {}, v)


@pytest.mark.parametrize("method", ["count_below", "determinant"])
@given(v=bad_values())
def test_jointed_beam_lam(method, v):
    call(f"JointedBeam.{method}", getattr(BEAM, method), "lam", {}, v)


@pytest.mark.parametrize("name", ["n_modes", "n_monitor", "damping", "p0_max", "rel_tol"])
@given(v=st.one_of(bad_values(), bad_counts()))
def test_jointed_beam_critical_force(name, v):
    call("JointedBeam.critical_force", BEAM.critical_force, name, {}, v, check=check_critical)


@pytest.mark.parametrize("name", ["n_monitor", "damping", "p0_max"])
@settings(max_examples=15)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_jointed_beam_convergence(name, v):
    call("JointedBeam.convergence", BEAM.convergence, name, dict(n_modes=[8, 12]), v, check=check_convergence)


@settings(max_examples=20)
@given(v=st.one_of(bad_values(), bad_arrays(), st.lists(bad_counts(), min_size=1, max_size=3)))
def test_jointed_beam_convergence_n_modes(v):
    call("JointedBeam.convergence", BEAM.convergence, "n_modes", {}, v, check=check_convergence)


@pytest.mark.parametrize("name", ["n_monitor", "rtol", "n_max", "damping", "p0_max"])
@settings(max_examples=15)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_jointed_beam_converged_critical_force(name, v):
    call(
        "JointedBeam.converged_critical_force",
        BEAM.converged_critical_force,
        name,
        dict(n_max=16, rtol=1e-3),
        v,
        check=check_convergence,
    )


@pytest.mark.parametrize("name", ["x", "derivative"])
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_modes_shape(name, v):
    modes = BEAM.modes(4)
    call("Modes.shape", modes.shape, name, dict(x=[0.0, 0.5, 1.0], derivative=0), v)


# ----------------------------------------------------------------------------------------------
# RitzModel
# ----------------------------------------------------------------------------------------------
@given(v=st.one_of(bad_values(), bad_counts()))
def test_ritz_model(v):
    call("RitzModel", flexlv.RitzModel, "n_modes", dict(vehicle=BEAM), v)


@given(v=bad_values())
def test_ritz_model_beam(v):
    call("RitzModel", flexlv.RitzModel, "vehicle", dict(n_modes=8), v)


@pytest.mark.parametrize("method", ["stiffness", "mu", "frequencies", "state_eigenvalues"])
@given(v=bad_values())
def test_ritz_model_p0(method, v):
    call(f"RitzModel.{method}", getattr(MODEL, method), "p0", {}, v)


@pytest.mark.parametrize("method", ["damping_matrix", "state_eigenvalues"])
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_ritz_model_damping(method, v):
    kwargs = dict(p0=10.0) if method == "state_eigenvalues" else {}
    call(f"RitzModel.{method}", getattr(MODEL, method), "damping", kwargs, v)


@given(v=bad_values())
def test_ritz_model_generalized_force(v):
    call("RitzModel.generalized_force", MODEL.generalized_force, "x", {}, v)


@pytest.mark.parametrize("name", ["p0s", "with_critical", "n_monitor"])
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_ritz_model_sweep(name, v):
    call("RitzModel.sweep", MODEL.sweep, name, dict(p0s=[0.0, 50.0], with_critical=True), v)


@pytest.mark.parametrize("name", ["n_monitor", "p0_max", "rel_tol"])
@given(v=st.one_of(bad_values(), bad_counts()))
def test_ritz_model_critical_force(name, v):
    call("RitzModel.critical_force", MODEL.critical_force, name, {}, v, check=check_critical)


@given(v=st.one_of(bad_values(), bad_arrays()))
def test_ritz_model_critical_force_damped(v):
    call("RitzModel.critical_force(damping)", MODEL.critical_force, "damping", {}, v, check=check_critical)


@pytest.mark.parametrize("name", ["n_monitor", "p0_max", "rel_tol"])
@given(v=st.one_of(bad_values(), bad_counts()))
def test_ritz_model_critical_force_damped_options(name, v):
    kw = dict(damping=0.01)
    call("RitzModel.critical_force(damping)", MODEL.critical_force, name, kw, v, check=check_critical)


@given(z=st.floats(min_value=0.0, max_value=10.0))
def test_damped_critical_force_is_always_a_sane_result(z):
    """Any admissible ζ: a finite P0cr (or the documented none), never a round-off artefact
    below the undamped paradox range."""
    c = MODEL.critical_force(damping=z)
    check_critical(c)
    if 0.0 < z <= 1e-2:
        assert 103.0 <= c.p0 <= 109.3


# ----------------------------------------------------------------------------------------------
# batches and maps
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["l1", "kr", "ks"])
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_critical_force_points_arrays(name, v):
    valid = dict(l1=[0.2], kr=[3000.0], ks=[3000.0])
    call("critical_force_points", flexlv.critical_force_points, name, valid, v, check=check_batch)


@pytest.mark.parametrize("name", ["n_modes", "n_monitor", "p0_max"])
@given(v=st.one_of(bad_values(), bad_counts()))
def test_critical_force_points_options(name, v):
    valid = dict(l1=[0.2], kr=[3000.0], ks=[3000.0])
    call("critical_force_points", flexlv.critical_force_points, name, valid, v, check=check_batch)


@pytest.mark.parametrize("name", ["l1", "kr", "ks"])
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_stability_map_axes(name, v):
    valid = dict(l1=[0.2], kr=[3000.0], ks=[3000.0], progress=False)
    call("stability_map", flexlv.stability_map, name, valid, v, check=check_map)


@pytest.mark.parametrize("name", ["n_modes", "n_monitor", "chunk_size", "progress", "executor", "checkpoint"])
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_stability_map_options(name, v, tmp_path_factory):
    if name == "checkpoint" and isinstance(v, (str, bytes)) and v:
        v = str(tmp_path_factory.mktemp("ckpt") / "x") if isinstance(v, str) else v
    valid = dict(l1=[0.2], kr=[3000.0], ks=[3000.0], progress=False)
    call("stability_map", flexlv.stability_map, name, valid, v, check=check_map)


@pytest.mark.parametrize("name", ["l1", "kr", "ks", "n_modes", "n_monitor", "p0_max", "n_points"])
@settings(max_examples=20)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_frequency_sweep(name, v):
    valid = dict(PAPER, n_points=20)
    call("frequency_sweep", flexlv.frequency_sweep, name, valid, v)


@pytest.mark.parametrize("name", ["i", "j", "k"])
@given(v=st.one_of(bad_values(), bad_counts()))
def test_map_indexing(name, v):
    idx = dict(i=0, j=1, k=1)
    call("StabilityMap.critical", SMALL_MAP.critical, name, idx, v, check=check_critical)
    call("StabilityMap.beam", SMALL_MAP.beam, name, idx, v)


# the map's views and its file loader: tests/maps/test_fault_campaign_maps.py


# ----------------------------------------------------------------------------------------------
# the finite-element oracle
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["l1", "kr", "ks", "n_elements", "boundary", "axial_load"])
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_finite_element_beam(name, v):
    valid = dict(l1=0.2, kr=3000.0, ks=3000.0, n_elements=12)
    call("FiniteElementBeam", FiniteElementBeam, name, valid, v)


@pytest.mark.parametrize("name", ["n_monitor", "p0_max", "p0_step", "rel_tol"])
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_finite_element_critical_force(name, v):
    kw = dict(p0_max=200.0)
    call("FiniteElementBeam.critical_force", FE.critical_force, name, kw, v, check=check_critical)


@pytest.mark.parametrize(
    "method, name",
    [
        ("frequencies", "p0"),
        ("stiffness", "p0"),
        ("natural_frequencies", "n"),
        ("eigenvalue_count_below", "lam"),
    ],
)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_finite_element_methods(method, name, v):
    call(f"FiniteElementBeam.{method}", getattr(FE, method), name, {}, v)


# ----------------------------------------------------------------------------------------------
# the command line
# ----------------------------------------------------------------------------------------------
CLI_VALID = {"l1": "0.2", "kr": "10,3000", "ks": "3000", "n-modes": "8", "n-monitor": "4", "dpi": "20"}
CLI_PARAMS = {
    "l1": "l1",
    "kr": "kr",
    "ks": "ks",
    "n-modes": "n_modes",
    "n-monitor": "n_monitor",
    "chunk-size": "chunk_size",
    "converge": "converge",
    "rtol": "rtol",
    "dpi": "dpi",
}


def _cli_map(option: str, tmp_path_factory):
    def run(value):
        out = tmp_path_factory.mktemp("cli")
        args = {**CLI_VALID, option: str(value)}
        argv = ["map", "--quiet", "--no-checkpoint", "--out", str(out)]
        argv += [f"--{k}={v}" for k, v in args.items()]
        import contextlib
        import io

        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            try:
                rc = cli.main(argv)
            except SystemExit as exc:  # argparse
                rc = exc.code
        if rc == 2:
            raise ValueError(err.getvalue())
        assert rc == 0, err.getvalue()
        return (
            grid.StabilityMap.load(out / "stability_map_N8.nc")
            if (out / "stability_map_N8.nc").exists()
            else None
        )

    return run


@pytest.mark.parametrize("option", sorted(CLI_PARAMS))
@settings(max_examples=8)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_cli_map(option, v, tmp_path_factory):
    call(
        "CLI map",
        _cli_map(option, tmp_path_factory),
        CLI_PARAMS[option],
        None,
        v,
        check=lambda m: m is None or check_map(m),
    )
