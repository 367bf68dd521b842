"""The docs say what the code does: every key of the scenario schema, every figure kind, every
metric summary and every registered type is documented, and the counts the docs state are right.

When one of these fails after you added a schema key, a figure kind, a summary or a type, the
message names what to document and where."""

import re
import typing
from pathlib import Path

import pytest
from pydantic import BaseModel

from animat.dsl import schema

DOCS = Path(__file__).resolve().parents[1] / "docs"
LANGUAGE = DOCS / "scenario-language.md"
NUMBERS = {w: i for i, w in enumerate("zero one two three four five six seven eight nine ten eleven twelve "
                                      "thirteen fourteen fifteen sixteen seventeen eighteen nineteen twenty".split())}


def _models(tp) -> list[type[BaseModel]]:
    """The pydantic models inside an annotation (through list, dict, Optional, Union, Annotated)."""
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return [tp]
    out = []
    for arg in typing.get_args(tp):
        out += _models(arg)
    return out


def schema_keys(model: type[BaseModel] = schema.ScenarioSpec, prefix: str = "") -> dict[str, str]:
    """Every key a scenario file may hold, as ``dotted.path -> Model.field`` (ComponentSpec's own params
    excepted: each world's and module's params are documented in modules.md)."""
    out = {}
    for name, f in model.model_fields.items():
        key = f.alias or name
        out[f"{prefix}{key}"] = f"{model.__name__}.{name}"
        for sub in _models(f.annotation):
            if sub is not model:
                out.update(schema_keys(sub, f"{prefix}{key}."))
    return out


def section(text: str, number: int) -> str:
    """Section ``## N.`` of a Markdown file, up to the next ``## ``."""
    m = re.search(rf"^## {number}\. .*?(?=^## |\Z)", text, re.S | re.M)
    assert m, f"no section '## {number}.'"
    return m.group(0)


def mentioned(key: str, text: str) -> bool:
    return f"`{key}`" in text or re.search(rf"(^|[\s{{,]){re.escape(key)}:", text, re.M) is not None


def home(text: str, top: str) -> tuple[str, str]:
    """(heading, text) of the section that documents the top-level key ``top``: the ``## N. top...``
    section, or "Top-level keys" for a key without a section of its own."""
    sections = re.findall(r"^(## \d+\. (.*?))\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    for heading, title, body in sections:
        if re.match(rf"`?{re.escape(top)}\b", title):
            return heading, body
    heading, _, body = next(s for s in sections if s[1].startswith("Top-level keys"))
    return heading, body


def test_every_schema_key_is_documented_in_its_section():
    text = LANGUAGE.read_text()
    missing = {}
    for path, where in schema_keys().items():
        heading, body = home(text, path.split(".")[0])
        if not mentioned(path.split(".")[-1], body):
            missing[path] = (where, heading)
    assert not missing, (
        "docs/scenario-language.md does not document these scenario keys; document each as `key` (what it "
        "means, its default) in the section named:\n"
        + "\n".join(f"  {p}  ({w}) in '{h}'" for p, (w, h) in sorted(missing.items())))


def _literal_values(tp) -> list:
    if typing.get_origin(tp) is typing.Literal:
        return list(typing.get_args(tp))
    return [v for a in typing.get_args(tp) for v in _literal_values(a)]


def figure_kinds() -> list[str]:
    """Every registered figure kind (one model per kind, animat/figure.py; entry points animat.figures)."""
    from animat.registry import FIGURES

    kinds = FIGURES.names()
    assert kinds, "no figure kinds registered"
    return kinds


def test_every_figure_kind_is_in_the_figures_table_and_the_count_is_right():
    figures = section(LANGUAGE.read_text(), 12)
    rows = re.findall(r"^\| `(\w+)` \| `", figures, re.M)  # the kind table: | `kind` | `needs` | draws |
    kinds = figure_kinds()
    missing = [k for k in kinds if k not in rows]
    assert not missing, ("docs/scenario-language.md §12 has no row in its table of kinds for: "
                         + ", ".join(missing) + " (add `| `kind` | `what it needs` | what it draws |`)")
    for word in re.findall(r"There are (\w+) kinds", figures):
        assert NUMBERS.get(word, word) == len(kinds), f"§12 says '{word}' kinds; there are {len(kinds)}"


def test_every_summary_is_documented_in_the_metrics_section():
    metrics = section(LANGUAGE.read_text(), 8)
    summaries = typing.get_args(schema.Summary)
    missing = [s for s in summaries if f"`{s}`" not in metrics]
    assert not missing, "docs/scenario-language.md §8 does not document the summaries " + ", ".join(missing)
    assert "`criterion`" in metrics  # trials_to and steps_to need it


def test_every_registered_type_is_in_the_contents_of_modules_md():
    from animat.registry import MODULES, WORLDS

    text = (DOCS / "modules.md").read_text()
    contents = text[text.index("Contents:"):text.index("\n## ")]
    missing = sorted(n for n in [*WORLDS, *MODULES] if f"[{n}]" not in contents and f"`{n}`" not in contents)
    assert not missing, "docs/modules.md's Contents list does not name: " + ", ".join(missing)


@pytest.mark.parametrize("doc", sorted(p.name for p in DOCS.glob("*.md")))
def test_relative_links_point_at_files_that_exist(doc):
    text = (DOCS / doc).read_text()
    for target in re.findall(r"\]\(([^)#:\s]+)(?:#[^)]*)?\)", text):
        assert (DOCS / target).exists(), f"docs/{doc} links to {target}, which does not exist"


def test_writing_a_module_says_what_a_broken_entry_point_does():
    text = " ".join((DOCS / "writing-a-module.md").read_text().split())
    assert "fails to import makes every scenario fail to load" not in text
    assert "is skipped with a warning" in text


def test_the_helpers_find_nested_keys():
    keys = schema_keys()
    assert keys["schedule.phases.stop.for_trials"] == "StopSpec.for_trials"
    assert keys["figures.kind"] == "FigureSpec.kind" and keys["record.trials"] == "RecordSpec.trials"
    assert _models(list[schema.StopSpec] | None) == [schema.StopSpec]


def test_defaults_are_written_as_in_a_scenario_file_not_as_python():
    text = (DOCS / "modules.md").read_text()
    reprs = re.findall(r"\| `([A-Z]\w*\([^`]*\)|True|False|None|'[^`']*')` \|", text)
    assert not reprs, f"docs/modules.md shows defaults as Python reprs: {reprs[:5]} (write them as YAML)"
