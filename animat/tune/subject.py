"""What a tuning run tunes: one scenario (a *subject*) or several variants, each with the same
space (where it applies), budget and seeds, read and checked before anything runs."""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from animat.dsl.errors import Problem, ScenarioError
from animat.dsl.loader import Document, apply_overrides, load_text
from animat.dsl.tune import ParamRange, TuneSpec
from animat.rundir import name_problem

from .space import SCHEDULE_KINDS, applicable, lookup, write_setting


@dataclass
class Plan:
    """The tuning spec with its seeds fixed, shared by every subject."""

    spec: TuneSpec
    tune_seed: int
    confirm_seed: int
    confirm_runs: int
    name: str


@dataclass
class Subject:
    """One scenario under tuning: its document and the part of the space it has."""

    name: str
    file: str
    text: str
    doc: Document
    space: dict[str, ParamRange]
    skipped: list[str] = field(default_factory=list)

    def document(self, setting: dict[str, Any], seed: int, runs: int, where: dict[str, Any],
                 bare: bool) -> Document:
        """The scenario with ``setting`` written in, run with ``runs`` seeds of scenario seed ``seed``;
        the sweep axes in ``where`` narrowed to that value; ``bare``: no expect/record/figures (tuning)."""
        doc = self.doc.copy()
        data = doc.data
        write_setting(data, setting)
        data["seed"], data["runs"] = seed, runs
        data.pop("tune", None)
        data.pop("quick", None)
        for text in self.narrowing(where):
            axis, _, value = text[len("sweep."):].partition("=")
            data["sweep"][axis] = json.loads(value)
        if bare:
            for key in ("expect", "record", "figures"):
                data.pop(key, None)
        return doc

    def narrowing(self, where: dict[str, Any]) -> list[str]:
        """``--set`` values that narrow this subject's sweep axes in ``where`` to their one value."""
        sweep = self.doc.data.get("sweep") or {}
        return [f"sweep.{axis}={json.dumps([value])}" for axis, value in where.items() if axis in sweep]

    def current(self) -> dict[str, Any]:
        """The values the file has for the space's paths (a schedule's start value), those inside their range."""
        out = {}
        for path, r in self.space.items():
            _, value = lookup(self.doc.data, path)
            if isinstance(value, dict):
                kinds = [k for k in SCHEDULE_KINDS if isinstance(value.get(k), list)]
                value = value[kinds[0]][0] if kinds else None
            if r.kind == "choice":
                ok = value in r.choice
            else:
                ok = isinstance(value, (int, float)) and not isinstance(value, bool) and \
                    r.bounds[0] <= value <= r.bounds[1]
            if ok:
                out[path] = int(value) if r.kind == "int" else (float(value) if r.kind != "choice" else value)
        return out

    def best_data(self, setting: dict[str, Any], seed: int, runs: int) -> dict:
        """best.yaml: the whole scenario (its sweep and expect as written) with the best setting in."""
        data = copy.deepcopy(self.doc.data)
        write_setting(data, setting)
        data["seed"], data["runs"] = seed, runs
        data.pop("tune", None)
        return data


def _tune_problems(exc: ValidationError, doc: Document) -> list[Problem]:
    from animat.dsl.validate import pydantic_problems

    return pydantic_problems(exc, doc, ("tune",), TuneSpec)


def load_plan(file: str, text: str, sets: list[str], variants: list[str]) -> tuple[Plan, list[Subject]]:
    """Read a tuning file (a scenario with ``tune:``, or a file of ``name:`` and ``tune:`` with
    ``variants:``) and its subjects; every problem is a located :class:`ScenarioError`."""
    from animat.dsl.validate import validate

    doc = load_text(text, file)
    if sets:
        doc = apply_overrides(doc, sets)
    data = doc.data if isinstance(doc.data, dict) else {}
    if "tune" not in data:
        raise ScenarioError([doc.problem((), "no tune: section (see docs/tuning.md)")])
    try:
        spec = TuneSpec.model_validate(data["tune"])
    except ValidationError as exc:
        raise ScenarioError(_tune_problems(exc, doc)) from None
    if problems := size_problems(spec, doc):
        raise ScenarioError(problems)
    base = Path(file).parent
    if variants:
        paths = [(v, ("--variants",)) for v in variants]
    elif spec.variants:
        paths = [(str(base / v), ("tune", "variants", i)) for i, v in enumerate(spec.variants)]
    else:
        paths = []
    if not paths:
        extra = set(data) - {"tune"}
        if not extra - {"name", "about"}:
            raise ScenarioError([doc.problem(("tune",), "a file of only tune: needs variants: [scenario files] "
                                             "(or give --variants)", key=True)])
        subjects = [_subject(file, text, doc, spec, doc)]
    else:
        subjects = []
        problems = []
        for path, where in paths:
            try:
                vtext = Path(path).read_text(encoding="utf-8")
            except OSError as exc:
                problems.append(doc.problem(where, f"cannot read variant '{path}': {exc.strerror}"))
                continue
            try:
                subjects.append(_subject(path, vtext, load_text(vtext, path), spec, doc))
            except ScenarioError as exc:
                problems.extend(exc.problems)
        if problems:
            raise ScenarioError(problems)
    names = [s.name for s in subjects]
    if len(set(names)) != len(names):
        raise ScenarioError([doc.problem(("tune", "variants"), f"variants must have distinct names, got {names}")])
    unused = [p for p in spec.space if not any(p in s.space for s in subjects)]
    if unused:
        raise ScenarioError([doc.problem(("tune", "space", p), f"'{p}' is set in no scenario tuned "
                                         f"({', '.join(s.file for s in subjects)})", key=True) for p in unused])
    first = validate(subjects[0].doc)
    confirm_seed = spec.confirm.seed if spec.confirm.seed is not None else first.spec.seed
    tune_seed = spec.seed if spec.seed is not None else confirm_seed + 1
    if tune_seed == confirm_seed:
        raise ScenarioError([doc.problem(("tune", "seed"), f"the tuning seed ({tune_seed}) must differ from the "
                                         "confirmation seed: the confirmation runs on seeds no setting saw")])
    confirm_runs = spec.confirm.runs or first.spec.runs
    if confirm_runs < 2:
        raise ScenarioError([doc.problem(("tune", "confirm", "runs"), "the confirmation needs at least 2 runs "
                                         "for an interval (the scenario has 1; give confirm: {runs: N})")])
    name = str(data.get("name") or subjects[0].name)
    if (why := name_problem(name)) is not None:  # the tuning run directory is runs/<name>/...
        raise ScenarioError([doc.problem(("name",), f"the name names the tuning run's folder: {why}")])
    plan = Plan(spec, tune_seed, confirm_seed, confirm_runs, name)
    for s in subjects:
        _check_subject(plan, s, doc)
    return plan, subjects


MAX_SETTINGS = 10_000  # settings per variant: each keeps its folder of jobs, each is a row of the study


def size_problems(spec: TuneSpec, doc: Document) -> list[Problem]:
    """A budget past the stated bounds, refused before any scenario is validated or any setting runs: more
    than MAX_SETTINGS settings, more than MAX_RUNS tuning seeds or confirmation runs."""
    from animat.dsl.limits import MAX_RUNS

    out = []
    if spec.settings > MAX_SETTINGS:
        out.append(doc.problem(("tune", "settings"), f"{spec.settings:,} settings (× {spec.runs:,} tuning seeds = "
                               f"{spec.settings * spec.runs:,} runs per variant, each setting with its own folder "
                               f"of jobs); the limit is {MAX_SETTINGS:,}"))
    if spec.runs > MAX_RUNS:
        out.append(doc.problem(("tune", "runs"), f"{spec.runs:,} tuning seeds per setting; the limit is {MAX_RUNS:,}"))
    if spec.confirm.runs is not None and spec.confirm.runs > MAX_RUNS:
        out.append(doc.problem(("tune", "confirm", "runs"), f"{spec.confirm.runs:,} confirmation runs; the limit "
                               f"is {MAX_RUNS:,}"))
    return out


def _subject(file: str, text: str, doc: Document, spec: TuneSpec, tune_doc: Document) -> Subject:
    from animat.dsl.validate import validate

    if spec.set:  # tune.set: every variant tuned on the same changed task
        try:
            doc = apply_overrides(doc, spec.set)
            validate(doc)
        except ScenarioError as exc:
            raise ScenarioError([_override_problem(p, tune_doc, file) for p in exc.problems]) from None
    scenario = validate(doc)  # the variant as written must be valid
    space = applicable(doc.data, spec.space)
    skipped = [p for p in spec.space if p not in space]
    return Subject(scenario.name, file, text, doc, space, skipped)


def batch_problems(subject: Subject) -> list[str]:
    """Why ``subject``'s space cannot be evaluated as rows of one batch (empty when it can)."""
    from animat.dsl.validate import validate
    from animat.row_params import problem

    types = validate(subject.doc).module_classes
    out = [msg for path in subject.space if (msg := problem(path, types))]
    out += [f"'{path}': a choice of {r.choice} cannot differ between rows (numbers only)"
            for path, r in subject.space.items() if r.kind == "choice"
            and not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in r.choice)]
    return out


def _override_problem(p: Problem, tune_doc: Document, file: str) -> Problem:
    """A problem that an entry of ``tune.set`` caused, located at that entry of the tuning file."""
    if p.file != "--set":
        return p
    return tune_doc.problem(("tune", "set", p.line - 1), f"{file}: {p.path}: {p.message}")


def _check_subject(plan: Plan, s: Subject, tune_doc: Document) -> None:
    """Validate the extremes of every range and the objective on this subject before any setting runs."""
    from animat.dsl.validate import validate

    spec = plan.spec
    problems: list[Problem] = []
    scenario = validate(s.doc)
    metrics = scenario.metric_names()
    if spec.objective.metric not in metrics:
        problems.append(tune_doc.problem(("tune", "objective", "metric"), f"'{spec.objective.metric}' is not a "
                                         f"metric of {s.name} (metrics: {', '.join(metrics)})"))
    axes = scenario.spec.sweep
    for path in s.space:
        if path in axes:
            problems.append(tune_doc.problem(("tune", "space", path), f"'{path}' is a sweep axis of {s.name}: "
                                             "tune it or sweep it, not both", key=True))
    for axis, value in spec.objective.where.items():
        if axis not in axes:
            found, fixed = lookup(s.doc.data, axis)
            if not (found and fixed == value):
                problems.append(tune_doc.problem(("tune", "objective", "where"), f"'{axis}' is not a sweep axis of "
                                                 f"{s.name} (sweep: {', '.join(axes) or 'none'}), nor set to "
                                                 f"{value!r} there"))
        elif value not in axes[axis]:
            problems.append(tune_doc.problem(("tune", "objective", "where"), f"{axis}={value!r} is not one of "
                                             f"{s.name}'s sweep values {axes[axis]}"))
    if spec.batch > 1:
        problems += [tune_doc.problem(("tune", "batch"), f"{s.name}: {msg}; give batch: 1")
                     for msg in batch_problems(s)]
    if problems:
        raise ScenarioError(problems)
    for key, seed, runs in ((("tune", "runs"), plan.tune_seed, spec.runs),
                            (("tune", "confirm", "runs"), plan.confirm_seed, plan.confirm_runs)):
        try:  # the runs as such (a batch's memory, the jobs), before any setting is written in
            validate(s.document({}, seed, runs, spec.objective.where, bare=True))
        except ScenarioError as exc:
            msgs = "; ".join(f"{p.path}: {p.message}" for p in exc.problems)
            raise ScenarioError([tune_doc.problem(key, f"{runs:,} runs make {s.name} invalid: {msgs}")]) from None
    for path, r in s.space.items():
        for value in (r.choice if r.kind == "choice" else r.bounds):
            doc = s.document({path: value}, plan.tune_seed, spec.runs, spec.objective.where, bare=True)
            try:
                validate(doc)
            except ScenarioError as exc:
                msgs = "; ".join(f"{p.path}: {p.message}" for p in exc.problems)
                raise ScenarioError([tune_doc.problem(("tune", "space", path), f"{value!r} makes {s.name} "
                                                      f"invalid: {msgs}")]) from None
