"""Reading rules back out of a GBF network (thesis 4.3: "and vice versa").

Unit i of a ``gbf`` coder (centre c_i, information matrix H_i, scale p̂_i) read by a
linear layer with weights v_i becomes the rule

    if x_1 is (c_i1, w_i1) and … then y is v_i with weight ∝ p̂_i |H_i|^½

where (c_ij, w_ij) is the unit's *projected* membership function for input j: the
marginal of its Gaussian along x_j, with w_ij² = (H_i⁻¹)_jj. For an axis-aligned field
this is exact: the rules compute the network's output (:mod:`.seed` runs the other
way, and extract∘seed is the identity). A field that learning has rotated cannot be
said by a rule; how far it has turned is reported per unit as

- ``tilt_deg``: the angle in degrees between the field's major axis (the eigenvector
  of H⁻¹ with the largest eigenvalue) and the nearest coordinate axis — 0 when
  aligned, at most 45 in 2-D; meaningless for a nearly round field;
- ``coupling``: 1 − |H| / Π_j H_jj ∈ [0, 1) — 0 exactly when H is diagonal (Hadamard's
  inequality), approaching 1 as the field becomes a thin diagonal ridge; defined for
  any shape and any N.

Rule weights are relative (the output depends only on their ratios); extraction
writes them with the largest 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .rules import ANY, ANY_FACTOR, InputVariable, OutputVariable, Rule, RuleBase, Term


@dataclass(frozen=True)
class UnitShape:
    """What a rule cannot say about unit ``unit``: how far its field has turned from the axes."""

    unit: int
    tilt_deg: float
    coupling: float


def rotation(info: np.ndarray) -> tuple[float, float]:
    """(tilt_deg, coupling) of one information matrix H (N, N)."""
    N = info.shape[0]
    if N == 1 or not np.any(info[~np.eye(N, dtype=bool)]):  # axis-aligned: the axes are its own axes
        return 0.0, 0.0
    vals, vecs = np.linalg.eigh(np.linalg.inv(info))
    major = vecs[:, -1]
    tilt = float(np.degrees(np.arccos(min(1.0, float(np.max(np.abs(major)))))))
    diag = np.prod(np.diag(info))
    coupling = float(max(0.0, 1.0 - np.linalg.det(info) / diag))
    return tilt, coupling


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))


def network_rules(centres: np.ndarray, info: np.ndarray, scales: np.ndarray, alive: np.ndarray,
                  consequents: dict[str, np.ndarray], template: RuleBase | None = None,
                  about: str = "") -> tuple[RuleBase, list[UnitShape]]:
    """The rule base of one network: ``centres`` (M, N), ``info`` (M, N, N), ``scales`` p̂ (M,),
    ``alive`` (M,), ``consequents`` output name -> (M,) weights of the layer that reads φ.

    ``template`` (the rule file the coder was seeded from, if any) gives the inputs' names,
    ranges and term names; a projected membership function equal to one of its terms
    takes that term's name, one equal to ``any`` leaves the input out of the rule."""
    M, N = centres.shape
    units = [i for i in range(M) if alive[i]]
    cov = np.linalg.inv(info[units])
    means = centres[units]
    widths = np.sqrt(np.einsum("mjj->mj", cov))
    sign, logdet = np.linalg.slogdet(info[units])
    logw = np.log(np.maximum(scales[units], 1e-300)) + 0.5 * logdet
    weights = np.exp(logw - logw.max())
    inputs, names = [], []
    for j in range(N):
        if template is not None and len(template.inputs) == N:
            t = template.inputs[j]
            name, low, high, any_width, known = t.name, t.low, t.high, t.any_width, t
        else:
            name = f"x{j}"
            low = float(np.min(means[:, j] - 3 * widths[:, j]))
            high = float(np.max(means[:, j] + 3 * widths[:, j]))
            any_width, known = ANY_FACTOR * (high - low), None
        low, high = min(low, float(means[:, j].min())), max(high, float(means[:, j].max()))
        terms: dict[str, Term] = {}
        per_unit = []
        for m in range(len(units)):
            mean, width = float(means[m, j]), float(widths[m, j])
            label = None
            if known is not None:
                if _close(mean, known.any_term.mean) and _close(width, known.any_width):
                    label = ANY
                else:
                    label = next((t.name for t in known.terms.values()
                                  if _close(mean, t.mean) and _close(width, t.width)), None)
            if label is None:
                label = next((t.name for t in terms.values() if _close(mean, t.mean) and _close(width, t.width)),
                             None)
            if label is None:
                label = _fresh(terms, known)
                terms[label] = Term(label, mean, width)
            elif label != ANY and label not in terms:
                terms[label] = known.terms[label]
            per_unit.append(label)
        inputs.append(InputVariable(name, low, high, dict(sorted(terms.items(), key=lambda kv: kv[1].mean)),
                                    any_width))
        names.append(per_unit)
    outputs = tuple(OutputVariable(o) for o in consequents)
    rules = tuple(Rule({inputs[j].name: names[j][m] for j in range(N) if names[j][m] != ANY},
                       {o: float(v[units[m]]) for o, v in consequents.items()}, float(weights[m]))
                  for m in range(len(units)))
    shapes = [UnitShape(i, *rotation(info[i])) for i in units]
    return RuleBase(tuple(inputs), outputs, rules, "<extracted>", about), shapes


def _fresh(terms: dict[str, Term], known: InputVariable | None) -> str:
    taken = set(terms) | (set(known.terms) if known is not None else set())
    k = 1
    while f"u{k}" in taken:
        k += 1
    return f"u{k}"


def extracted_data(rules: RuleBase, shapes: list[UnitShape], source: dict[str, Any]) -> dict[str, Any]:
    """The rule file ``animat fuzzy extract`` writes: the rules, then what they cannot say."""
    data = rules.to_data()
    data["extracted"] = {**source, "rotation": "tilt_deg: angle of the major axis from the nearest axis; "
                         "coupling: 1 − |H|/Π H_jj (0 = axis-aligned)",
                         "units": [{"rule": k, "unit": s.unit, "tilt_deg": round(s.tilt_deg, 3),
                                    "coupling": round(s.coupling, 6)} for k, s in enumerate(shapes)]}
    return data


class ExtractError(Exception):
    """A run directory, module or run that rules cannot be read from (the message says why)."""


def from_run(run_dir: str, module: str, run: int = 0, cell: int = 0) -> tuple[RuleBase, list[UnitShape], dict]:
    """The rules of the ``gbf`` coder ``module`` of run ``run`` (sweep cell ``cell``) in a run
    directory, from its last checkpoint (the state at the end of the run, or where it was
    interrupted). The consequents are the weights of every module whose ``features`` are
    ``module.phi`` and that has a linear layer ``w`` over them."""

    from animat.dsl import ScenarioError
    from animat.dsl.errors import suggest
    from animat.rundir import RunDir, RunDirError

    rd = RunDir(run_dir)
    try:
        source = rd.source()
    except OSError as exc:
        raise ExtractError(f"{run_dir}: not a run directory ({exc.strerror}: {exc.filename})") from None
    except RunDirError as exc:
        raise ExtractError(str(exc)) from None
    try:
        scenario = rd.scenario(source)
    except ScenarioError as exc:
        raise ExtractError(f"{run_dir}: its scenario no longer validates:\n{exc}") from None
    gbfs = [n for n, c in scenario.module_classes.items() if c.type_name == "gbf"]
    if module not in gbfs:
        hint = suggest(module, gbfs)
        raise ExtractError(f"{run_dir}: no gbf module '{module}'{hint} (gbf modules: {', '.join(gbfs) or 'none'})")
    cells = len(scenario.cells) or 1
    if not 0 <= cell < cells:
        raise ExtractError(f"--cell {cell}: the run has {cells} cell{'s' if cells != 1 else ''} (0..{cells - 1})")
    if not 0 <= run < scenario.spec.runs:
        raise ExtractError(f"--run {run}: the run has {scenario.spec.runs} runs (0..{scenario.spec.runs - 1})")
    job = rd.job_of(scenario, run, cell, source.get("batch"))
    ckpt = rd.checkpoint(job)
    if not ckpt.exists():
        raise ExtractError(f"{run_dir}: no checkpoint {ckpt.name} (the run has not got that far)")
    try:
        state = rd.read_checkpoint(job)
    except RunDirError as exc:
        raise ExtractError(str(exc)) from None
    row = job.runs.index(run)
    net = {k: state.get(module, "out", k)[row] for k in ("centres", "info", "scales", "alive")}
    graph = scenario.graph
    consequents: dict[str, np.ndarray] = {}
    M = net["centres"].shape[0]
    for name in graph.order:
        ref = graph.sources[name].get("features")
        if ref is None or ref.module != module or ref.port != "phi" or not state.has(name, "state", "w"):
            continue
        w = state.get(name, "state", "w")[row]
        if w.shape[-1] != M:
            continue
        if w.ndim == 1:
            consequents[name] = w
        else:
            for a in range(w.shape[0]):
                consequents[name if w.shape[0] == 1 else f"{name}_{a}"] = w[a]
    if not consequents:
        raise ExtractError(f"{run_dir}: no module reads {module}.phi through a linear layer, so the rules "
                           "have no consequents")
    params = scenario.module_params[module]
    template = None
    if params.init.rules is not None:
        from .seed import rule_base

        try:
            template = rule_base(params.init.rules)
        except (OSError, ScenarioError):
            template = None
    rules, shapes = network_rules(net["centres"], net["info"], net["scales"], net["alive"], consequents,
                                  template, about=f"rules read from {module} of {run_dir}, run {run}")
    status = state.status or "unknown"
    meta = {"run_dir": str(run_dir), "module": module, "run": run, "cell": cell, "checkpoint": ckpt.name,
            "status": status, "consumers": sorted({n.rsplit("_", 1)[0] if n not in graph.order else n
                                                   for n in consequents})}
    if scenario.cells:
        meta["cell_params"] = scenario.cells[cell]
    return rules, shapes, meta
