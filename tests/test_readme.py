"""Every Python block of README.md runs as written, in order, in one namespace (sybil).

A block that is meant as a fragment only would need sybil's explicit ``<!-- skip: next -->`` marker;
the README has none, so every block is a complete, working example.
"""

from __future__ import annotations

from conftest import ROOT
from sybil import Sybil
from sybil.parsers.markdown import PythonCodeBlockParser, SkipParser


def test_every_python_block_of_the_readme_runs_in_order(monkeypatch, tmp_path):
    monkeypatch.chdir(ROOT)  # the README's paths are relative to the repository
    monkeypatch.setenv("MPLBACKEND", "Agg")
    document = Sybil(parsers=[PythonCodeBlockParser(), SkipParser()]).parse(ROOT / "README.md")
    examples = list(document)
    assert len(examples) >= 5
    for example in examples:
        example.evaluate()
    assert "<!-- skip" not in (ROOT / "README.md").read_text()
