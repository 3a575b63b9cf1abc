"""The package as a user meets it: the extension loads, ``import flexlv`` stays light (the heavy
libraries are imported on first use), every public name resolves, and the wheel's tag check."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

import flexlv

ROOT = Path(__file__).resolve().parents[1]

#: Imported by the stages, not by ``import flexlv``.
HEAVY = ("scipy.stats", "scipy.signal", "matplotlib", "xarray", "control", "dask", "h5py", "tqdm")


#: Public names added by later stages (each must stay public and listed in the API reference).
LATER_PUBLIC_NAMES = (
    "ascent_margins",
    "example_ascent",
    "AscentPoint",
    "LoopEigenvalues",
    "FiniteElementVehicle",
)


def test_extension_loads():
    assert flexlv.__version__
    assert issubclass(flexlv.ConvergenceError, RuntimeError)


def test_import_flexlv_imports_no_heavy_module():
    code = (
        "import sys, flexlv\n"
        f"print(','.join(m for m in {HEAVY!r} if m in sys.modules))\n"
        "print(','.join(sorted(m for m in sys.modules if m.startswith('flexlv.'))))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    heavy, ours = out.splitlines()
    assert heavy == "", f"import flexlv imported {heavy}"
    assert ours == "flexlv._core", f"import flexlv imported its stages: {ours}"


def test_every_public_name_resolves_and_is_listed():
    code = (
        "import sys, flexlv\n"
        "for n in flexlv.__all__: getattr(flexlv, n)\n"
        "import flexlv.control\n"
        "print(flexlv.PitchLoop.__module__, 'matplotlib' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split()[0] == "flexlv.control.loop"
    assert set(flexlv.__all__) <= set(dir(flexlv))
    assert set(flexlv.__all__) == {"__version__", "ConvergenceError", "DivergenceError", *flexlv._LAZY}
    assert {"structure", "maps", "dynamics", "control", "dispersions", "oracle"} <= set(dir(flexlv))
    for name in LATER_PUBLIC_NAMES:
        assert name in flexlv.__all__, name
    from flexlv.control import PitchLoop
    from flexlv.oracle import FiniteElementVehicle

    assert flexlv.PitchLoop is PitchLoop and flexlv.FiniteElementVehicle is FiniteElementVehicle
    assert flexlv.control.ascent_margins is flexlv.ascent_margins
    with pytest.raises(AttributeError, match="no attribute 'Pitchloop'"):
        _ = flexlv.Pitchloop


def test_stages_star_imported_for_type_checkers_export_exactly_their_names():
    """A stage that ``flexlv/__init__.py`` imports with ``*`` for the type checkers exports (its
    ``__all__``) exactly the names that flexlv resolves from it: what a type checker sees is what
    ``flexlv.<name>`` gives."""
    src = Path(flexlv.__file__).read_text(encoding="utf-8")
    stages = re.findall(r"^    from (flexlv\.\w+) import \*", src, re.M)
    assert len(stages) >= 4, stages
    for stage in stages:
        exported = set(importlib.import_module(stage).__all__)
        assert exported == {n for n, m in flexlv._LAZY.items() if m == stage}, stage


def test_paper_structure_summary_has_the_table():
    from flexlv.study.paper import PAPER_CASES, structure_summary

    s = structure_summary()
    rows = s["critical_force_table"]
    assert len(rows) == len(PAPER_CASES)
    paper = [r for r in rows if r["l1"] == 0.2][0]
    assert paper["kind_n8"] == "flutter" and paper["modes_n8"] == [1, 2]
    assert abs(paper["p0cr_converged"] - 109.3) < 0.1


def test_cli_reports_bad_input_without_traceback(capsys):
    from flexlv.study.cli import main

    assert main(["map", "--l1", "1.5", "--kr", "1:10:3", "--ks", "100:1000:3", "--out", "/tmp/x"]) == 2
    assert "l1" in capsys.readouterr().err


def _wheel_tag_checker():
    spec = importlib.util.spec_from_file_location("check_wheel_tag", ROOT / ".ci" / "check_wheel_tag.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_SHOW = """
flexlv-0.1.0-cp310-abi3-manylinux_2_28_x86_64.whl is consistent with the following platform tag:
"manylinux_2_17_x86_64".

The wheel references external versioned symbols in these system-provided shared libraries:
libc.so.6 with versions {'GLIBC_2.3', 'GLIBC_2.17'}
"""


def test_wheel_tag_check_accepts_a_confirmed_manylinux_tag():
    check = _wheel_tag_checker().check
    assert check(_SHOW, "flexlv-0.1.0-cp310-abi3-manylinux_2_28_x86_64.whl") == []
    assert check(_SHOW, "flexlv-0.1.0-cp310-abi3-manylinux_2_17_x86_64.manylinux2014_x86_64.whl") == []


def test_wheel_tag_check_refuses_plain_linux_old_glibc_and_non_abi3():
    check = _wheel_tag_checker().check
    assert "not a manylinux platform tag" in check(_SHOW, "flexlv-0.1.0-cp310-abi3-linux_x86_64.whl")[0]
    show_new = _SHOW.replace("manylinux_2_17_x86_64", "manylinux_2_34_x86_64")
    assert (
        "symbols need glibc 2.34" in check(show_new, "flexlv-0.1.0-cp310-abi3-manylinux_2_28_x86_64.whl")[0]
    )
    assert "expected cp310-abi3" in check(_SHOW, "flexlv-0.1.0-cp311-cp311-manylinux_2_28_x86_64.whl")[0]
    assert check("nothing", "flexlv-0.1.0-cp310-abi3-manylinux_2_28_x86_64.whl") != []


def _recipe(target: str) -> list[str]:
    lines = (ROOT / "Makefile").read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"{target}:"))
    body = []
    for line in lines[start + 1 :]:
        if not line.startswith("\t"):
            break
        body.append(line.strip())
    return body


def test_demo_shows_the_release_build_progress():
    """make demo's release build prints cargo's progress: maturin runs without -q/--quiet."""
    build = [line for line in _recipe("build-demo") if "maturin develop" in line]
    assert len(build) == 1 and "--release" in build[0]
    assert not re.search(r"(^|\s)(-q|--quiet)(\s|$)", build[0]), build[0]
    assert any(line.startswith("@echo") for line in _recipe("build-demo"))


def test_wheel_is_built_from_the_sdist_and_its_tag_checked():
    wheel, test = " ".join(_recipe("wheel")), " ".join(_recipe("test-wheel"))
    assert "maturin sdist" in wheel and "tar -xzf" in wheel and "maturin build --release" in wheel
    assert "--compatibility off" not in wheel and "auditwheel show" in test and "check_wheel_tag.py" in test
    assert "auditwheel" in (ROOT / "requirements-build.txt").read_text()


def test_readme_installs_from_a_clone_or_the_built_wheel():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    install = text[text.index("## Install") : text.index("## Quick start")]
    assert not re.search(r"pip install \"?flexlv\b", install), "an index install that fails"
    assert "pip install dist/flexlv-*.whl" in install and "make demo" in install
