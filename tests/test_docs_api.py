"""The API reference as docs/conf.py writes it: every public name of ``flexlv`` listed, with a
one-line summary that is a whole sentence (not cut at "Eq." or "Fig."), and short page titles in
the top bar. Checked without building the site (``make docs-strict`` builds it)."""

from __future__ import annotations

import importlib.util
import inspect
import re
from pathlib import Path

import pytest

import flexlv
from test_package import LATER_PUBLIC_NAMES

ROOT = Path(__file__).resolve().parents[1]

pytest.importorskip("sphinx")


@pytest.fixture(scope="module")
def conf():
    spec = importlib.util.spec_from_file_location("flexlv_docs_conf", ROOT / "docs" / "conf.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)  # writes docs/api.rst, patches autosummary's summary rule
    return module


def test_reference_lists_every_public_name(conf):
    text = (ROOT / "docs" / "api.rst").read_text(encoding="utf-8")
    listed = set(re.findall(r"^   (\w+)$", text, re.M))
    public = {n for n in flexlv.__all__ if not n.startswith("__")}
    assert public - listed == set()
    for name in LATER_PUBLIC_NAMES:
        assert name in listed, name
    assert "Dispersions\n-----------" in text and "Independent oracle" in text


def _summary(obj) -> str:
    from docutils.frontend import get_default_settings
    from docutils.parsers.rst import Parser
    from sphinx.ext.autosummary import extract_summary

    doc = inspect.getdoc(obj) or ""
    return extract_summary(doc.splitlines(), get_default_settings(Parser))


def test_summaries_are_whole_sentences(conf):
    cut = re.compile(r"(\bEqs?|\bFigs?|\bcf|\bvs|\be\.g|\bi\.e|\bNo)\.$")
    bad = {}
    for name in flexlv.__all__:
        if name.startswith("__"):
            continue
        s = _summary(getattr(flexlv, name))
        if not s or cut.search(s) or len(s.split()) < 3:
            bad[name] = s
    assert bad == {}, bad


def test_summary_rule_keeps_equation_references(conf):
    from docutils.frontend import get_default_settings
    from docutils.parsers.rst import Parser
    from sphinx.ext.autosummary import extract_summary

    lines = ["Coefficients of Eq. 18 of the rigid pitch channel. More text follows."]
    assert extract_summary(lines, get_default_settings(Parser)) == (
        "Coefficients of Eq. 18 of the rigid pitch channel."
    )


def test_top_bar_titles_are_short():
    text = (ROOT / "docs" / "index.md").read_text(encoding="utf-8")
    toc = re.search(r"```\{toctree\}\n(.*?)```", text, re.S)
    assert toc is not None
    entries = [line for line in toc.group(1).splitlines() if line and not line.startswith(":")]
    assert len(entries) >= 8
    for entry in entries:
        m = re.fullmatch(r"(.+?) <(.+)>", entry)
        assert m is not None, f"{entry!r} has no short title"
        assert len(m.group(1)) <= 12, entry
        page = m.group(2)
        assert page in ("api", "auto_examples/index") or (ROOT / "docs" / f"{page}.md").exists(), entry
