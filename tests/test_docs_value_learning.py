"""Every YAML snippet of the action-value learners' and wiring helpers' sections of docs/modules.md
and of docs/scenario-language.md's "Joining and slicing ports" is a scenario that validates."""

import re
from pathlib import Path

import pytest

from animat.dsl import load_scenario_text

DOCS = Path(__file__).resolve().parents[1] / "docs"
SECTIONS = [("modules.md", "### sarsa", "### Arbiters with any number of behaviours", "\n## "),
            ("scenario-language.md", "### Joining and slicing ports", None, "\n### ")]


def snippets():
    out = []
    for doc, start, last, end in SECTIONS:
        text = (DOCS / doc).read_text()
        i = text.index(start)
        j = text.find(end, text.index(last) if last else i + len(start))
        part = text[i:j if j >= 0 else len(text)]
        out += [pytest.param(block, id=f"{doc}:{block.split(chr(10))[0]}")
                for block in re.findall(r"```yaml\n(.*?)```", part, re.S)]
    return out


@pytest.mark.parametrize("block", snippets())
def test_snippet_validates(block):
    load_scenario_text(block)


def test_there_are_snippets():
    assert len(snippets()) >= 7
