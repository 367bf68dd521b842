"""A module's learned state from another run's checkpoint: ``load: {run: DIR, module: NAME}``.

Train a behaviour once and reuse it: a module spec with ``load:`` starts every run from the state a
module of another run directory ended with (its final checkpoint: the weights, centres, σ — every
array of the module's ``state``). By default run r of this scenario takes run r of the source; with
``from_run: k`` every run takes run k's. ``cell:`` picks the sweep cell of a swept source. The source
module must be of the same type, and every state array must have the same shape per run: anything else
is a validation error at the ``load:`` key, saying which array differs. With ``frozen: true`` beside
it the module then never learns (see :mod:`animat.scheduler`).

The source is read, and the shapes checked, by :func:`check` (the CLI calls it after validation:
``animat validate``, ``run``, ``sweep``) or else when a run is built (:func:`states`). Traces and other
within-trial arrays are cleared by the module's ``reset`` at the first trial as usual, so only what was
learned carries over. Loading draws no random numbers: every other component's stream is unchanged.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .dsl.errors import Problem

Preload = dict[str, dict[str, np.ndarray]]  # module -> state key -> (runs, ...) array for this scenario's runs


def check(scenario) -> None:
    """Read every ``load:`` source into ``scenario.preload``; a :class:`~animat.dsl.ScenarioError` with
    every located problem when one cannot be loaded."""
    from .dsl.errors import ScenarioError

    if scenario.preload is not None:
        return
    spec = scenario.spec
    preload, problems = load_states(spec, scenario.module_classes, scenario.module_params, scenario.graph,
                                    scenario.doc)
    if problems:
        raise ScenarioError(problems)
    scenario.preload = preload


def states(scenario) -> Preload:
    """The loaded state of every ``load:`` module (read once per scenario object)."""
    if scenario.preload is None:
        if not any(m.load for m in scenario.spec.agent.modules.values()):
            scenario.preload = {}
        else:
            check(scenario)
    return scenario.preload


def _source_dir(doc, text: str) -> Path:
    path = Path(text).expanduser()
    if not path.is_absolute() and doc.file[:1] != "<":
        path = Path(doc.file).resolve().parent / path
    return path


def load_states(spec, module_classes: dict, module_params: dict, graph, doc) -> tuple[Preload, list[Problem]]:
    """For every module spec with ``load:``, its state arrays for runs 0 … runs − 1, read from the source
    run directory's checkpoints, with the problems found (missing files, another type, other shapes)."""
    from .dsl.errors import ScenarioError
    from .rundir import RunDir, RunDirError

    out: Preload = {}
    problems: list[Problem] = []
    for name, mspec in spec.agent.modules.items():
        load = getattr(mspec, "load", None)
        if load is None or name not in module_classes:
            continue
        at = ("agent", "modules", name, "load")
        src_name = load.module or name
        path = _source_dir(doc, load.run)
        rd = RunDir(path)
        try:
            meta = rd.source()
            source = rd.scenario(meta)
        except (OSError, RunDirError, ScenarioError) as exc:
            problems.append(doc.problem(at + ("run",), f"cannot read the run directory {path}: "
                                        f"{getattr(exc, 'strerror', None) or exc}"))
            continue
        smods = source.spec.agent.modules
        if src_name not in smods:
            problems.append(doc.problem(at + ("module",), f"the run in {path} has no module '{src_name}' "
                                        f"(its modules: {', '.join(smods)})"))
            continue
        if source.module_classes[src_name] is not module_classes[name]:
            problems.append(doc.problem(at, f"{name} is a {module_classes[name].type_name} but {src_name} in {path} "
                                        f"is a {source.module_classes[src_name].type_name}"))
            continue
        n_cells = max(len(source.cells), 1)
        if load.cell >= n_cells:
            problems.append(doc.problem(at + ("cell",), f"the run in {path} has {n_cells} cell(s); cell {load.cell} "
                                        "does not exist"))
            continue
        src_runs = source.spec.runs
        wanted = [load.from_run] * spec.runs if load.from_run is not None else list(range(spec.runs))
        if max(wanted) >= src_runs:
            why = (f"from_run: {load.from_run}" if load.from_run is not None
                   else f"runs: {spec.runs} (run r takes the source's run r)")
            problems.append(doc.problem(at, f"the run in {path} has {src_runs} run(s), fewer than {why}; "
                                        "give from_run: k to start every run from run k"))
            continue
        batch = meta.get("batch")  # the --batch the source was run with, if any
        rows: dict[str, list[np.ndarray]] = {}
        try:
            for r in wanted:
                job = rd.job_of(source, r, load.cell, batch=batch)
                ck = rd.read_checkpoint(job)
                if ck.status != "complete":
                    raise RunDirError(f"{rd.checkpoint(job)}: its run is {ck.status}, not complete: "
                                      f"finish it first (animat run --resume {path})")
                state = ck.component(src_name, "state")
                row = list(job.runs).index(r)
                for k, v in state.items():
                    rows.setdefault(k, []).append(np.asarray(v)[row])
        except (OSError, RunDirError) as exc:
            problems.append(doc.problem(at + ("run",), str(exc)))
            continue
        arrays = {k: np.stack(v) for k, v in rows.items()}
        problems += [doc.problem(at, msg) for msg in
                     _shape_problems(name, module_classes[name], module_params[name], graph, arrays, path)]
        out[name] = arrays
    return out, problems


def _shape_problems(name, cls, params, graph, arrays: dict[str, np.ndarray], path: Path) -> list[str]:
    """The state arrays of ``name`` as built here (one run) against the loaded ones, key by key."""
    from .module import BuildContext
    from .seeds import RunStreams

    mod = cls(name, params)
    try:
        mod.setup(BuildContext(1, 0, np.zeros(1, np.int64), graph.in_shapes[name], graph.dims[name],
                               RunStreams(0, np.zeros(1, np.int64), f"module:{name}")))
    except Exception as exc:  # a sensor needs its world's view; it has no learned state to compare
        if not cls.state:
            return []
        return [f"cannot build {name} alone to check the loaded state's shapes: {exc}"]
    problems = []
    for k, want in mod.state_dict().items():
        if k not in arrays:
            problems.append(f"the checkpoint in {path} holds no {name}.{k}")
        elif arrays[k].shape[1:] != np.shape(want)[1:]:
            problems.append(f"{name}.{k} has shape {np.shape(want)[1:]} per run here but "
                            f"{arrays[k].shape[1:]} in {path}: the two modules are not the same size")
    return problems


def apply(module, arrays: dict[str, np.ndarray], runs: np.ndarray) -> None:
    """Put the loaded state of this batch's ``runs`` into ``module``."""
    current = module.state_dict()
    module.load_state_dict({k: (arrays[k][runs] if k in arrays else v) for k, v in current.items()})
