"""Sphinx configuration of the flexlv documentation (``make docs``; ``make test`` builds it with
warnings as errors)."""

import os
import re
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import flexlv  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))

project = "flexlv"
author = "the flexlv developers"
copyright = "2026, the flexlv developers (MIT licence)"
release = flexlv.__version__
version = release

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax served from the site itself: the docs read offline
    "sphinx.ext.intersphinx",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = [
    "_build",
    "scripts",
    "figures/*.json",
    "**/*.ipynb",
    "auto_examples/*.py",
    "auto_examples/*.zip",
]
suppress_warnings = ["myst.header"]

# Markdown (README, theory, validation, benchmarks): $…$ and $$…$$ maths, anchors for the headings.
myst_enable_extensions = ["dollarmath", "amsmath", "deflist"]
myst_heading_anchors = 3

# API reference from the docstrings (numpydoc style).
autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False, "show-inheritance": False}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

intersphinx_mapping: dict[str, tuple[str, None]] = {}  # no network at build time

# The gallery: every examples/plot_*.py runs at build time; its figures are kept.
sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "plot_gallery": "True",
    "matplotlib_animations": False,
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
}

html_theme = "pydata_sphinx_theme"
html_title = f"flexlv {release}"
# The top bar: one line (the short page titles of index.md's toctree, every page shown, no
# "More" menu).
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 10,
    "navbar_persistent": ["search-button"],  # the search as an icon: the wide field wraps the bar
}
html_static_path: list[str] = []


def _write_api_reference() -> None:
    """docs/api.rst from ``flexlv.__all__``, grouped by stage: every public name is documented
    and a name added to ``__all__`` appears without editing the docs."""
    titles = {
        "structure": "Structure",
        "maps": "Stability maps",
        "dynamics": "Dynamics",
        "control": "Control",
        "dispersions": "Dispersions",
        "ascent": "Ascent",
        "ascent_loop": "Margins along the ascent",
        "flight": "Flight plant",
        "oracle": "Independent oracle",
    }
    groups: dict[str, list[str]] = {}
    for name in flexlv.__all__:
        obj = getattr(flexlv, name)
        if name.startswith("__"):
            continue
        parts = getattr(obj, "__module__", "flexlv").split(".")
        stage = parts[1] if len(parts) > 1 and parts[0] == "flexlv" and parts[1] in titles else "errors"
        groups.setdefault(stage, []).append(name)
    lines = [
        "API reference",
        "=============",
        "",
        "Every public name is importable from ``flexlv`` directly; the subpackages group them by",
        "stage. Objects with dimensions take and return SI units; a non-dimensional value carries it",
        "in its name (``p0_bar`` = P0·L²/EI).",
        "",
        ".. currentmodule:: flexlv",
        "",
    ]
    for stage in [*titles, "errors"]:
        if stage not in groups:
            continue
        title = titles.get(stage, "Errors and other names")
        lines += [
            title,
            "-" * len(title),
            "",
            ".. autosummary::",
            "   :toctree: generated",
            "   :nosignatures:",
            "",
        ]
        lines += [f"   {n}" for n in groups[stage]] + [""]
    lines += [
        "The study (``flexlv paper``)",
        "----------------------------",
        "",
        ".. currentmodule:: flexlv.study",
        "",
        ".. autosummary::",
        "   :toctree: generated",
        "   :nosignatures:",
        "",
        "   paper.run",
        "   paper.write_outputs",
        "   paper.versions",
        "   report.write_report",
        "   figure_data.sweep_dataset",
        "   figure_data.time_response_dataset",
        "   figure_data.paradox_dataset",
        "   figure_data.loop_response_dataset",
        "   figure_data.linear_analysis_dataset",
        "   figure_data.margins_dataset",
        "   figure_data.frequency_response_dataset",
        "   figure_data.ascent_dataset",
        "   figure_data.write",
        "",
    ]
    text = "\n".join(lines)
    path = Path(__file__).with_name("api.rst")
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


_write_api_reference()


def _write_limits() -> None:
    """docs/generated/limits.md.inc (included by checking.md): the allowed ranges read from
    ``flexlv._core`` and the errors flexlv raises outside them, made by the flexlv being documented."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("_flexlv_limits", ROOT / "docs" / "scripts" / "limits.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.write(Path(__file__).with_name("generated") / "limits.md.inc")


_write_limits()


# Autosummary's one-line summary is a docstring's first sentence; a period that ends an
# abbreviation ("Eq. 18", "Fig. 7") does not end it.
SUMMARY_ABBREVIATIONS = (
    " Eq.",
    " Eqs.",
    "(Eq.",
    "(Eqs.",
    " Fig.",
    " Figs.",
    "(Fig.",
    " cf.",
    " vs.",
    " approx.",
)


def _patch_autosummary() -> None:
    from sphinx.ext import autosummary

    known = tuple(autosummary.WELL_KNOWN_ABBREVIATIONS)
    autosummary.WELL_KNOWN_ABBREVIATIONS = known + tuple(a for a in SUMMARY_ABBREVIATIONS if a not in known)


_patch_autosummary()


_BAR = re.compile(r"(?<![\\|])\|(?!\|)")


def _plain_bars(app, what, name, obj, options, lines) -> None:
    """Docstrings are plain text: ``|x|`` is an absolute value, not a reST substitution. Escape
    the bars (outside grid tables, inline literals and doctest lines) before docutils reads them."""
    for i, line in enumerate(lines):
        stripped = line.strip()
        if stripped.startswith(("+-", "+=", ">>>", "...")) or (
            stripped.startswith("| ") and stripped.endswith(" |")
        ):
            continue
        parts = line.split("``")
        lines[i] = "``".join(_BAR.sub(r"\\|", p) if k % 2 == 0 else p for k, p in enumerate(parts))


def setup(app):
    app.connect("autodoc-process-docstring", _plain_bars, priority=100)
