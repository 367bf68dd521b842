"""``use:`` — reusable sub-graphs ("behaviours") that a scenario includes with parameters.

The user's reference is docs/scenario-language.md, section "use:".

A template is a YAML file::

    about: what the behaviour does
    params:                       # each with a default; $name in a module's values takes it
      cruise: {default: 0.4, about: forward speed (m/s)}
    inputs:                       # ports the behaviour reads from outside: in.<name> inside it
      bump: {about: a collision flag}
    modules:                      # an ordinary agent graph; names are local to the template
      steer: {type: unicycle, inputs: {u: actor.action}, cruise: $cruise}
    exports:                      # the ports the scenario may name as <instance>.<export>
      command: steer.out

and a scenario includes it as a module entry with ``use:``::

    agent:
      modules:
        nav: {use: local_navigation, with: {cruise: 0.3}, inputs: {bump: touch.bump}}
      commands: {drive: nav.command}

``use:`` names a shipped template (a ``<name>.yaml`` in a folder registered under the entry point group
``animat.templates``; animat ships ``behaviours/templates/local_navigation.yaml``) or a
file relative to the scenario (``my/behaviour.yaml``). The entry is replaced by the template's
modules, renamed ``<instance>_<module>`` (``nav_steer``); references inside the template are
renamed with them, ``in.<name>`` becomes the entry's input, and ``<instance>.<export>`` anywhere
in the scenario (module inputs, commands, metrics, records, figures, stops) becomes the exported
port. Every problem is reported at its place, in the scenario or in the template file. A value
``$name`` is replaced only when it is the whole value; ``--set agent.modules.nav.with.cruise=0.3``
sets a parameter before the expansion.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path
from typing import Any

from .errors import Problem, ScenarioError, suggest
from .loader import Document, load_file

TEMPLATE_KEYS = ("about", "params", "inputs", "modules", "exports")
USE_KEYS = ("use", "with", "inputs")
REF = re.compile(r"^(?P<prev>prev\()?(?P<mod>[A-Za-z_][A-Za-z0-9_]*)\.(?P<port>[A-Za-z_][A-Za-z0-9_]*)\)?$")


def _locate(name: str, scenario_file: str) -> tuple[Path | None, str]:
    """(the template file, "") or (None, why not). A .yaml path is read relative to the scenario and
    must resolve (symlinks followed) inside the scenario's folder; a name is a template shipped through
    the ``animat.templates`` entry points (:func:`animat.registry.templates`)."""
    if name.endswith((".yaml", ".yml")):
        try:
            folder = (Path(scenario_file) if scenario_file[:1] != "<" else Path("x")).resolve().parent
            resolved = (folder / name).resolve()
        except (OSError, RuntimeError):  # a symlink loop (RuntimeError before Python 3.13)
            return None, f"cannot resolve '{name}' (a symlink loop?)"
        if not resolved.is_relative_to(folder):
            return None, f"'{name}' is outside the scenario's folder ({folder}); a template must be inside it"
        if not resolved.is_file():
            return None, f"no template file '{name}' (a .yaml path is read relative to the scenario)"
        return resolved, ""
    if "/" in name or "\\" in name or ".." in name:
        return None, (f"'{name}' is outside the shipped templates: a template name has no folders "
                      "(or give a .yaml path relative to the scenario)")
    from ..registry import templates

    shipped = templates()
    if len(shipped.get(name, [])) > 1:
        return None, f"template '{name}' is shipped twice: {' and '.join(str(p) for p in shipped[name])}"
    if name not in shipped:
        known = sorted(shipped)
        return None, (f"no template '{name}'{suggest(name, known)} (shipped: {', '.join(known) or 'none'}; "
                      "or give a .yaml path relative to the scenario)")
    return shipped[name][0], ""


def expand_uses(doc: Document) -> Document:
    """Replace every ``use:`` entry of ``agent.modules`` by its template's modules (see above)."""
    agent = doc.data.get("agent") if isinstance(doc.data, dict) else None
    modules = agent.get("modules") if isinstance(agent, dict) else None
    if not isinstance(modules, dict) or not any(isinstance(v, dict) and "use" in v for v in modules.values()):
        return doc
    doc = doc.copy()
    modules = doc.data["agent"]["modules"]
    problems: list[Problem] = []
    exports: dict[str, tuple[str, dict[str, str]]] = {}  # instance -> (template name, export -> ref)
    out: dict[str, Any] = {}
    for inst, entry in modules.items():
        if not (isinstance(entry, dict) and "use" in entry):
            out[inst] = entry
            continue
        base = ("agent", "modules", inst)
        expanded = _expand(doc, inst, entry, base, problems)
        if expanded is None:
            continue
        mods, marks, exp, tname = expanded
        for name in mods:
            if name in modules or name in out:
                problems.append(doc.problem(base, f"the template's module '{name[len(inst) + 1:]}' becomes "
                                            f"'{name}', which the scenario already names", key=True))
        out.update(mods)
        exports[inst] = (tname, exp)
        _remark(doc, base, marks)
    doc.data["agent"]["modules"] = out
    problems += _rewrite_exports(doc, exports)
    if problems:
        raise ScenarioError(problems)
    return doc


def _expand(doc: Document, inst: str, entry: dict, base: tuple, problems: list):
    """(modules, marks, exports, template name) of one ``use:`` entry, or None after a problem."""
    for key in entry:
        if key not in USE_KEYS:
            problems.append(doc.problem(base + (key,), f"unknown key '{key}' in a use: entry{suggest(key, USE_KEYS)} "
                                        "(use:, with:, inputs:)", key=True))
            return None
    name = entry["use"]
    if not isinstance(name, str) or not name:
        problems.append(doc.problem(base + ("use",), "expected a template name (local_navigation) or a .yaml path"))
        return None
    path, why = _locate(name, doc.file)
    if path is None:
        problems.append(doc.problem(base + ("use",), why))
        return None
    try:
        tdoc = load_file(str(path))
    except ScenarioError as exc:
        problems.extend(exc.problems)
        return None
    t = tdoc.data
    if not isinstance(t, dict) or not isinstance(t.get("modules"), dict):
        problems.append(tdoc.problem((), "expected a template: a mapping with modules: (and params:, inputs:, "
                                     "exports:)"))
        return None
    for key in t:
        if key not in TEMPLATE_KEYS:
            problems.append(tdoc.problem((key,), f"unknown key '{key}'{suggest(key, TEMPLATE_KEYS)}", key=True))
    params = t.get("params") or {}
    given = entry.get("with") or {}
    if not isinstance(given, dict):
        problems.append(doc.problem(base + ("with",), "expected a mapping of template parameters"))
        return None
    values: dict[str, tuple[Any, tuple]] = {}  # name -> (value, (document, path) of its mark)
    for k, spec in params.items():
        if not (isinstance(spec, dict) and "default" in spec):
            problems.append(tdoc.problem(("params", k), "expected {default: ..., about: ...}"))
            continue
        values[k] = (spec["default"], (tdoc, ("params", k, "default")))
    for k, v in given.items():
        if k not in params:
            problems.append(doc.problem(base + ("with", k), f"'{name}' has no parameter '{k}'{suggest(k, params)} "
                                        f"(parameters: {', '.join(params) or 'none'})", key=True))
            continue
        values[k] = (v, (doc, base + ("with", k)))
    wired = entry.get("inputs") or {}
    declared = t.get("inputs") or {}
    for k in wired:
        if k not in declared:
            problems.append(doc.problem(base + ("inputs", k), f"'{name}' has no input '{k}'{suggest(k, declared)} "
                                        f"(inputs: {', '.join(declared) or 'none'})", key=True))
    local = set(t["modules"])
    mods: dict[str, Any] = {}
    marks: list = []  # (new path, document, old path)
    for mname, spec in t["modules"].items():
        new = f"{inst}_{mname}"
        tpath = ("modules", mname)
        marks.append(((new,), tdoc, tpath))
        spec = copy.deepcopy(spec)
        if isinstance(spec, dict):
            for key, v in list(spec.items()):
                if key == "inputs" and isinstance(v, dict):
                    for port, ref in v.items():
                        r = _local_ref(ref, inst, local, wired, declared, tdoc, tpath + ("inputs", port), doc, base,
                                       problems)
                        if r is not None:
                            v[port] = r
                else:
                    spec[key] = _substitute(v, values, tdoc, tpath + (key,), (new, key), marks, problems)
        mods[new] = spec
    exports = {}
    for ex, ref in (t.get("exports") or {}).items():
        m = REF.match(ref) if isinstance(ref, str) else None
        if not m or m["prev"] or m["mod"] not in local:
            problems.append(tdoc.problem(("exports", ex), f"expected <module>.<port> of a module of the template, "
                                         f"got {ref!r}"))
            continue
        exports[ex] = f"{inst}_{m['mod']}.{m['port']}"
    return mods, marks, exports, name


def _local_ref(ref: Any, inst: str, local: set, wired: dict, declared: dict, tdoc: Document, tpath: tuple,
               doc: Document, base: tuple, problems: list) -> str | None:
    m = REF.match(ref) if isinstance(ref, str) else None
    if not m:
        return None  # validation reports it, at the template's mark
    mod, port, prev = m["mod"], m["port"], bool(m["prev"])
    if mod == "world":
        return ref
    if mod == "in":
        if port not in declared:
            problems.append(tdoc.problem(tpath, f"in.{port} is not one of the template's inputs "
                                         f"({', '.join(declared) or 'none'})"))
            return None
        if port not in wired:
            problems.append(doc.problem(base, f"the template needs input '{port}': give inputs: {{{port}: ...}}"))
            return None
        outer = wired[port]
        return f"prev({outer})" if prev else outer
    if mod in local:
        target = f"{inst}_{mod}.{port}"
        return f"prev({target})" if prev else target
    problems.append(tdoc.problem(tpath, f"unknown module '{mod}'{suggest(mod, sorted(local) + ['world', 'in'])} "
                                 "(a template names its own modules, world. or in.)"))
    return None


def _substitute(v: Any, values: dict, tdoc: Document, tpath: tuple, npath: tuple, marks: list,
                problems: list) -> Any:
    if isinstance(v, str) and v.startswith("$"):
        key = v[1:]
        if key not in values:
            problems.append(tdoc.problem(tpath, f"unknown parameter '{key}'{suggest(key, values)} "
                                         f"(parameters: {', '.join(values) or 'none'})"))
            return v
        value, (src, spath) = values[key]
        marks.append((npath, src, spath))
        return copy.deepcopy(value)
    if isinstance(v, dict):
        return {k: _substitute(x, values, tdoc, tpath + (k,), npath + (k,), marks, problems) for k, x in v.items()}
    if isinstance(v, list):
        return [_substitute(x, values, tdoc, tpath + (i,), npath + (i,), marks, problems) for i, x in enumerate(v)]
    return v


def _remark(doc: Document, base: tuple, marks: list) -> None:
    """Marks of the expanded modules: template positions (parameters: where their value was given)."""
    root = base[:-1]
    before = {id(doc): (dict(doc.values), dict(doc.keys))}  # the use: entry's own marks, before they go
    for table in (doc.values, doc.keys):
        for p in [p for p in table if p[:len(base)] == base]:
            del table[p]
    for new, src, old in marks:
        values, keys = before.get(id(src), (src.values, src.keys))
        for table, stable in ((doc.values, values), (doc.keys, keys)):
            for p, mark in stable.items():
                if p[:len(old)] == old:
                    table[root + new + p[len(old):]] = mark


def _rewrite_exports(doc: Document, exports: dict) -> list[Problem]:
    """``<instance>.<export>`` → the exported port, wherever the scenario names a port."""
    problems: list[Problem] = []
    if not exports:
        return problems

    def fix(ref: Any, path: tuple) -> Any:
        m = REF.match(ref) if isinstance(ref, str) else None
        if not m or m["mod"] not in exports:
            return ref
        tname, table = exports[m["mod"]]
        if m["port"] not in table:
            problems.append(doc.problem(path, f"'{m['mod']}' ({tname}) exports no port '{m['port']}'"
                                        f"{suggest(m['port'], table)} (exports: {', '.join(table) or 'none'})"))
            return ref
        return f"prev({table[m['port']]})" if m["prev"] else table[m["port"]]

    data = doc.data
    agent = data["agent"]
    for name, spec in agent["modules"].items():
        if isinstance(spec, dict) and isinstance(spec.get("inputs"), dict):
            for port, ref in spec["inputs"].items():
                spec["inputs"][port] = fix(ref, ("agent", "modules", name, "inputs", port))
    for cmd, ref in (agent.get("commands") or {}).items():
        agent["commands"][cmd] = fix(ref, ("agent", "commands", cmd))
    for section, keys in (("metrics", ("port",)), ("record", ("port",)),
                          ("figures", ("input", "output", "points", "policy", "values", "centres", "info", "weights"))):
        for i, item in enumerate(data.get(section) or []):
            if isinstance(item, str) and section == "record":
                data[section][i] = fix(item, (section, i))
            elif isinstance(item, dict):
                for k in keys:
                    if k in item:
                        item[k] = fix(item[k], (section, i, k))
                if section == "figures" and isinstance(item.get("ports"), list):
                    item["ports"] = [fix(p, (section, i, "ports", j)) for j, p in enumerate(item["ports"])]
    sched = data.get("schedule") or {}
    stops = [(("schedule", "stop", i), s) for i, s in enumerate(sched.get("stop") or [])]
    stops += [(("schedule", "phases", j, "stop", i), s) for j, ph in enumerate(sched.get("phases") or [])
              if isinstance(ph, dict) for i, s in enumerate(ph.get("stop") or [])]
    for path, s in stops:
        if isinstance(s, dict) and "port" in s:
            s["port"] = fix(s["port"], path + ("port",))
    return problems
