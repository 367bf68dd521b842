"""``animat schema``: the scenario language, with every registered type's params, as JSON Schema."""

from __future__ import annotations

import copy
import importlib.util
import json
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from animat.cli.main import app
from animat.registry import MODULES, WORLDS
from animat.schema_export import scenario_json_schema

SCENARIOS = sorted((Path(__file__).resolve().parents[1] / "scenarios").glob("*.yaml"))
HAVE_JSONSCHEMA = importlib.util.find_spec("jsonschema") is not None


@pytest.fixture(scope="module")
def schema() -> dict:
    return scenario_json_schema()


def _deref(schema: dict, node: dict) -> dict:
    while "$ref" in node:
        assert node["$ref"].startswith("#/$defs/"), node["$ref"]
        node = schema["$defs"][node["$ref"][len("#/$defs/"):]]
    return node


def _branches(schema: dict, title: str) -> dict[str, dict]:
    """Registered type name -> its object schema, from the ``oneOf`` of $defs[title]."""
    out = {}
    for ref in schema["$defs"][title]["oneOf"]:
        branch = _deref(schema, ref)
        const = branch["properties"].get("type", {}).get("const")
        if const is not None:
            out[const] = branch
    return out


def _refs(node: Any) -> list[str]:
    if isinstance(node, dict):
        own = [node["$ref"]] if isinstance(node.get("$ref"), str) else []
        return own + [r for v in node.values() for r in _refs(v)]
    if isinstance(node, list):
        return [r for v in node for r in _refs(v)]
    return []


def test_serialisable_2020_12(schema: dict) -> None:
    text = json.dumps(schema, allow_nan=False)
    assert json.loads(text) == schema
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["title"] and "$id" not in schema
    assert schema["type"] == "object" and "agent" in schema["properties"]


def test_every_ref_resolves(schema: dict) -> None:
    refs = _refs(schema)
    assert refs
    for ref in refs:
        assert ref.startswith("#/$defs/"), ref
        assert ref[len("#/$defs/"):] in schema["$defs"], ref


def test_lists_every_registered_type(schema: dict) -> None:
    assert MODULES and WORLDS
    assert set(_branches(schema, "Module")) == set(MODULES)
    assert set(_branches(schema, "World")) == set(WORLDS)
    modules = _deref(schema, schema["$defs"]["AgentSpec"]["properties"]["modules"]
                     ["additionalProperties"])
    assert modules is schema["$defs"]["Module"]
    assert _deref(schema, schema["properties"]["world"]) is schema["$defs"]["World"]
    for name, cls in MODULES.items():
        branch = _branches(schema, "Module")[name]
        assert branch["additionalProperties"] is False
        assert set(branch["properties"]) == {"type", "inputs", *cls.Params.model_fields}
        assert set(branch["properties"]["inputs"]["properties"]) == set(cls.inputs)
    for name, cls in WORLDS.items():
        branch = _branches(schema, "World")[name]
        assert set(branch["properties"]) == {"type", *cls.Params.model_fields}


def test_rate_accepts_a_number_or_a_schedule(schema: dict) -> None:
    lr = _deref(schema, _branches(schema, "Module")["td_critic"]["properties"]["lr"])
    forms = lr["anyOf"]
    assert {"type": "number"} in forms
    assert any(f.get("required") == ["linear", "over"] for f in forms)


def _check_keys(schema: dict, data: dict) -> list[str]:
    """Keys of the world and of each module not allowed for its type; required keys missing."""
    problems = []
    worlds, modules = _branches(schema, "World"), _branches(schema, "Module")
    entries = [("world", data["world"], worlds)]
    entries += [(f"agent.modules.{n}", m, modules) for n, m in data["agent"]["modules"].items()]
    use = _deref(schema, {"$ref": "#/$defs/module.use"})
    for where, entry, table in entries:
        if "use" in entry:  # a template instance: checked against the use: branch
            problems += [f"{where}.{k}: not allowed" for k in sorted(set(entry) - set(use["properties"]))]
            continue
        branch = table.get(entry["type"])
        if branch is None:
            problems.append(f"{where}: type {entry['type']!r} not in the schema")
            continue
        extra = set(entry) - set(branch["properties"])
        missing = set(branch.get("required", [])) - set(entry)
        problems += [f"{where}.{k}: not allowed" for k in sorted(extra)]
        problems += [f"{where}.{k}: required" for k in sorted(missing)]
        if "inputs" in entry:
            ports = branch["properties"]["inputs"]["properties"]
            problems += [f"{where}.inputs.{p}: no such port" for p in sorted(set(entry["inputs"])
                                                                          - set(ports))]
    return problems


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_scenario_files_fit(schema: dict, path: Path) -> None:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert _check_keys(schema, data) == []
    if HAVE_JSONSCHEMA:
        import jsonschema

        jsonschema.Draft202012Validator.check_schema(schema)
        errors = [e.message for e in jsonschema.Draft202012Validator(schema).iter_errors(data)]
        assert errors == []


def test_a_misspelt_param_does_not_fit(schema: dict) -> None:
    data = yaml.safe_load(SCENARIOS[0].read_text(encoding="utf-8"))
    bad = copy.deepcopy(data)
    name, module = next(iter(bad["agent"]["modules"].items()))
    module["sizee"] = 3
    module.setdefault("inputs", {})["nope"] = "world.state"
    bad["world"]["sates"] = 5
    assert _check_keys(schema, bad) == [
        "world.sates: not allowed",
        f"agent.modules.{name}.sizee: not allowed",
        f"agent.modules.{name}.inputs.nope: no such port",
    ]
    if HAVE_JSONSCHEMA:
        import jsonschema

        assert not jsonschema.Draft202012Validator(schema).is_valid(bad)


def test_cli_schema(tmp_path: Path, schema: dict) -> None:
    result = CliRunner().invoke(app, ["schema"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output) == schema
    out = tmp_path / "scenario.schema.json"
    assert CliRunner().invoke(app, ["schema", "--out", str(out)]).exit_code == 0
    assert json.loads(out.read_text()) == schema


def test_figures_are_a_discriminated_union_over_the_kinds(schema: dict) -> None:
    from animat.registry import FIGURES

    figures = schema["properties"]["figures"]
    assert _deref(schema, figures["items"]) is schema["$defs"]["Figure"]
    union = schema["$defs"]["Figure"]
    assert union["discriminator"]["propertyName"] == "kind"
    assert set(union["discriminator"]["mapping"]) == set(FIGURES.names())
    sweep = _deref(schema, {"$ref": union["discriminator"]["mapping"]["sweep"]})
    assert {"metric", "x"} <= set(sweep["required"]) and sweep["additionalProperties"] is False

