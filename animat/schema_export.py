"""The scenario language as JSON Schema (draft 2020-12), for editors and other tools.

The pydantic :class:`~animat.dsl.schema.ScenarioSpec` describes the frame of a
scenario file, but leaves each component's params open (they are validated by the
component's own ``Params`` once its ``type`` is resolved). Here ``world`` and every
``agent.modules.*`` entry become a ``oneOf`` over the registered types, each an
object with ``type: {const: name}``, (for modules) ``inputs``, and that type's
params, so that an editor can complete and check every key.

The schema describes what may be *written* in a file: where the language accepts a
shorthand (``metrics: [trials]``, ``record: [a.port]``, the mapping form of
``expect:``, a number or ``{linear: [a, b], over: N}`` for a rate) the shorthand is
allowed too, not only the form it is read into.

Use it with ``animat schema --out scenario.schema.json`` and, in VS Code's YAML
extension, ``# yaml-language-server: $schema=scenario.schema.json``.
"""

from __future__ import annotations

import copy
import functools
import math
import re
from collections.abc import Callable
from typing import Any

from pydantic.json_schema import GenerateJsonSchema, JsonSchemaValue

DRAFT = "https://json-schema.org/draft/2020-12/schema"
REF = "#/$defs/"
LATER = "$ref-later"  # a $ref that pydantic must not try to resolve while generating
SCHEDULE_DEF = "ScheduleValue"
STATS = ["mean", "median", "sd", "min", "max", "argmin", "argmax"]


# ----------------------------------------------------------------------------- shorthand forms


def _schedule_value() -> dict[str, Any]:
    """What ``animat.dsl.schedules`` reads: a number or a linear/exponential schedule."""
    pair = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
    positive = {**pair, "items": {"type": "number", "exclusiveMinimum": 0}}
    common = {
        "over": {"type": "integer", "minimum": 1, "description": "counts to go from start to end"},
        "per": {"enum": ["step", "trial"], "default": "step",
                "description": "count learning steps or trials"},
    }

    def form(kind: str, ends: dict) -> dict:
        return {"type": "object", "title": kind,
                "properties": {kind: {**ends, "description": "[start, end]"}, **common},
                "required": [kind, "over"], "additionalProperties": False}

    return {
        "title": "Schedule",
        "description": "A number, or a value that changes over training: "
                       "{linear: [start, end], over: N} or {exponential: [start, end], over: N}, "
                       "optionally per: trial.",
        "anyOf": [{"type": "number"}, form("linear", pair), form("exponential", positive)],
    }


@functools.cache
def _input_forms() -> dict[Callable, Callable[[GenerateJsonSchema, dict], JsonSchemaValue]]:
    """Before-validators of the language, each with the schema of what it accepts."""
    from .dsl import schedules
    from .dsl import schema as dsl

    def schedule(gen: GenerateJsonSchema, core: dict) -> JsonSchemaValue:
        return {LATER: SCHEDULE_DEF}

    def name_or(doc: str) -> Callable[[GenerateJsonSchema, dict], JsonSchemaValue]:
        def form(gen: GenerateJsonSchema, core: dict) -> JsonSchemaValue:
            inner = gen.generate_inner(core["schema"])
            return {"anyOf": [{"type": "string", "description": doc}, inner]}

        return form

    def expect(gen: GenerateJsonSchema, core: dict) -> JsonSchemaValue:
        mapping = {
            "type": "object",
            "description": "metric -> rule, or metric -> {stat: rule}: {trials: {mean: '<= 60'}}",
            "additionalProperties": {"anyOf": [
                {"type": "string"},
                {"type": "object", "propertyNames": {"enum": STATS},
                 "additionalProperties": {"type": "string"}},
            ]},
        }
        return {"anyOf": [gen.generate_inner(core["schema"]), mapping]}

    return {
        schedules._parse: schedule,
        dsl._metric: name_or("a built-in metric: " + ", ".join(dsl.BUILTIN_METRICS)),
        dsl._record: name_or("module.port or world.output, recorded at trial ends"),
        dsl._expect: expect,
    }


class _Generator(GenerateJsonSchema):
    """pydantic's generator, but a before-validator's shorthand input forms are allowed."""

    def function_before_schema(self, schema: Any) -> JsonSchemaValue:
        form = _input_forms().get(schema.get("function", {}).get("function"))
        if form is not None and self.mode == "validation":
            return form(self, schema)
        return super().function_before_schema(schema)


# ----------------------------------------------------------------------------- helpers


def _walk_refs(node: Any, fn: Callable[[str], str]) -> None:
    """Rewrite every ``$ref`` in ``node`` (in place) with ``fn``."""
    if isinstance(node, dict):
        for k, v in node.items():
            if k == "$ref" and isinstance(v, str):
                node[k] = fn(v)
            else:
                _walk_refs(v, fn)
    elif isinstance(node, list):
        for v in node:
            _walk_refs(v, fn)


def _refs(node: Any) -> set[str]:
    found: set[str] = set()

    def note(ref: str) -> str:
        if ref.startswith(REF):
            found.add(ref[len(REF):])
        return ref

    _walk_refs(node, note)
    return found


def _finish(x: Any) -> Any:
    """Plain JSON: deferred refs made real; inf or NaN (a default, a bound) written as a string."""
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    if isinstance(x, dict):
        return {("$ref" if k == LATER else k): (REF + v if k == LATER else _finish(v))
                for k, v in x.items()}
    if isinstance(x, list):
        return [_finish(v) for v in x]
    return x


def _unique(name: str, defs: dict) -> str:
    out, i = name, 2
    while out in defs:
        out, i = f"{name}{i}", i + 1
    return out


def _params_schema(cls: type, defs: dict[str, Any]) -> dict[str, Any]:
    """``cls.Params``'s schema, its own ``$defs`` merged into ``defs`` (renamed on a clash)."""
    schema = _finish(cls.Params.model_json_schema(schema_generator=_Generator))
    own = schema.pop("$defs", {})
    renames: dict[str, str] = {}
    for name, sub in own.items():
        if name in defs and defs[name] != sub:
            renames[name] = _unique(f"{cls.type_name}_{name}", defs)

    def fix(ref: str) -> str:
        name = ref[len(REF):]
        return REF + renames.get(name, name) if ref.startswith(REF) else ref

    _walk_refs(schema, fix)
    for name, sub in own.items():
        _walk_refs(sub, fix)
        defs[renames.get(name, name)] = sub
    if "$ref" in schema and "properties" not in schema:  # a self-referencing Params
        schema = copy.deepcopy(defs[schema["$ref"][len(REF):]])
    return schema


def _summary(cls: type) -> str:
    doc = (cls.__doc__ or "").strip().splitlines()
    return doc[0] if doc else ""


def _component(kind: str, name: str, cls: type, defs: dict[str, Any]) -> dict[str, Any]:
    """One registered type as an object schema: ``type``, ``inputs`` (modules) and params."""
    params = _params_schema(cls, defs)
    props: dict[str, Any] = {"type": {"const": name, "description": f"the {kind} type"}}
    required = ["type"]
    if kind == "module":
        props["inputs"] = _inputs_schema(cls)
        if props["inputs"].get("required"):
            required.append("inputs")
    for key, sub in params.get("properties", {}).items():
        props.setdefault(key, sub)  # type and inputs belong to the spec, never to Params
    required += [r for r in params.get("required", []) if r not in ("type", "inputs")]
    extra = params.get("additionalProperties", False)
    out = {"title": f"{name} ({kind})", "description": _summary(cls), "type": "object",
           "properties": props, "required": required, "additionalProperties": extra is True}
    if not out["description"]:
        del out["description"]
    return out


def _shape(shape: tuple) -> str:
    return "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def _inputs_schema(cls: type) -> dict[str, Any]:
    from .graph import REF as PORT_REF

    pattern = re.sub(r"\?P<\w+>", "", PORT_REF.pattern)  # ECMA-262 has no named groups
    ports = {p: {"type": "string", "pattern": pattern,
                 "description": " ".join(x for x in (spec.doc, f"shape {_shape(spec.shape)}",
                                                     "(optional)" if spec.optional else "") if x)}
             for p, spec in cls.inputs.items()}
    out: dict[str, Any] = {"type": "object",
                           "description": "port -> module.port | world.output | prev(module.port)",
                           "properties": ports, "additionalProperties": False}
    numbered = getattr(cls.inputs, "pattern", None)  # slots of any count (behaviours/wiring.py NumberedPorts)
    if numbered:
        out["patternProperties"] = {numbered: {"type": "string", "pattern": pattern}}
    required = [p for p, spec in cls.inputs.items() if not spec.optional]
    if required:
        out["required"] = required
    return out


def _plugin(kind: str) -> dict[str, Any]:
    """A type named ``package.module:Class`` from a package listed under ``plugins:``."""
    name = {"type": "string", "pattern": r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$",
            "description": "package.module:Class (listed under plugins:)"}
    props: dict[str, Any] = {"type": name}
    if kind == "module":
        props["inputs"] = {"type": "object", "additionalProperties": {"type": "string"}}
    return {"title": f"plug-in {kind}", "type": "object", "properties": props, "required": ["type"],
            "additionalProperties": True}


def _use() -> dict[str, Any]:
    """A ``use:`` entry (animat/dsl/templates.py): a template's name or file, its params, its inputs."""
    return {"title": "use: a template", "type": "object",
            "properties": {"use": {"type": "string", "description": "a shipped template's name "
                                   "(local_navigation) or a YAML file relative to the scenario"},
                           "with": {"type": "object", "description": "the template's params"},
                           "inputs": {"type": "object", "additionalProperties": {"type": "string"},
                                      "description": "the template's in.<name> inputs"}},
            "required": ["use"], "additionalProperties": False}


# ----------------------------------------------------------------------------- the schema


def scenario_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a scenario file, with every registered type's params.

    ``world`` and each module are a ``oneOf`` over the registered types (``$defs``
    ``World`` and ``Module``; one ``$defs`` entry per type, e.g. ``module.td_critic``),
    plus a plug-in form ``package.module:Class`` whose params are not known here.
    Every ``$ref`` points into the top-level ``$defs``. The result is plain JSON data.
    """
    from .dsl.schema import ScenarioSpec
    from .registry import FIGURES, MODULES, WORLDS

    tables = {"module": MODULES.available(), "world": WORLDS.available()}
    root = _finish(ScenarioSpec.model_json_schema(schema_generator=_Generator))
    defs: dict[str, Any] = root.pop("$defs", {})
    defs[SCHEDULE_DEF] = _schedule_value()

    for kind, title in (("world", "World"), ("module", "Module")):
        table = tables[kind]
        branches = []
        for name, cls in sorted(table.items()):
            key = _unique(f"{kind}.{name}", defs)
            defs[key] = _component(kind, name, cls, defs)
            branches.append({"$ref": REF + key})
        plugin = _unique(f"{kind}.plugin", defs)
        defs[plugin] = _plugin(kind)
        branches.append({"$ref": REF + plugin})
        if kind == "module":  # a use: entry, expanded into the template's modules at load
            use = _unique("module.use", defs)
            defs[use] = _use()
            branches.append({"$ref": REF + use})
        known = ", ".join(sorted(table)) or "none"
        defs[title] = {"title": title, "oneOf": branches,
                       "description": f"a {kind}: its type and params (registered types: {known})"}

    # A phase may override any param of the world (the world's type is given once, above).
    overrides = [{"type": "object", "title": name,
                  "properties": {k: v for k, v in defs[f"world.{name}"]["properties"].items()
                                 if k != "type"}, "additionalProperties": False}
                 for name in sorted(tables["world"]) if f"world.{name}" in defs]
    defs["WorldOverrides"] = {"description": "world param overrides for this phase",
                              "anyOf": overrides or [{"type": "object"}]}
    phase = defs.get("PhaseSpec", {}).get("properties", {})
    if "world" in phase:
        phase["world"] = {"$ref": REF + "WorldOverrides", "default": {}}

    # figures: one model per kind, a discriminated union on kind
    kinds = []
    for name, cls in sorted(FIGURES.available().items()):
        sub = cls.model_json_schema(ref_template=REF + "{model}")
        defs.update(sub.pop("$defs", {}))
        key = _unique(f"figure.{name}", defs)
        sub["title"] = f"{name} (figure)"
        defs[key] = sub
        kinds.append(key)
    defs["Figure"] = {"title": "Figure", "oneOf": [{"$ref": REF + k} for k in kinds],
                      "discriminator": {"propertyName": "kind",
                                        "mapping": {k.split(".", 1)[1]: REF + k for k in kinds}},
                      "description": f"a figure: its kind and the kind's keys (kinds: {', '.join(FIGURES.names())})"}
    _walk_refs(defs, lambda r: REF + "Module" if r == REF + "ModuleSpec" else r)
    _walk_refs(root, lambda r: REF + "Figure" if r == REF + "FigureSpec" else r)
    world = root.get("properties", {}).get("world", {})
    root["properties"]["world"] = {"$ref": REF + "World",
                                   "description": "the environment: its type and params"}
    if isinstance(world, dict) and world.get("description"):
        root["properties"]["world"]["description"] = world["description"]

    # Keep only the definitions something still refers to.
    live: set[str] = set()
    todo = list(_refs(root))
    while todo:
        name = todo.pop()
        if name in live or name not in defs:
            continue
        live.add(name)
        todo.extend(_refs(defs[name]))
    root["$defs"] = {k: v for k, v in defs.items() if k in live}

    root.pop("title", None)
    return _finish({"$schema": DRAFT, "title": "animat scenario", **root})


__all__ = ["scenario_json_schema"]
