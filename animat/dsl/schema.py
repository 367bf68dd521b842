"""The scenario language: pydantic models of the YAML file (the front end).

Module and world params are validated in a second pass by the component's own
``Params`` once its ``type`` is resolved (see :mod:`animat.dsl.validate`).
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, field_validator, model_validator

from .tune import TuneSpec


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ComponentSpec(BaseModel):
    """``type`` plus the component's own params (validated later by its ``Params``)."""

    model_config = ConfigDict(extra="allow")
    type: str = Field(description="registered type name, or package.module:Class from a plug-in")

    def params(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


class LoadSpec(Strict):
    """Start a module from the state another run's module ended with (animat/preload.py)."""

    run: str = Field(description="the run directory (relative to the scenario file's folder)")
    module: str | None = Field(None, description="the module's name there (default: this module's name)")
    cell: int = Field(0, ge=0, description="the sweep cell of a swept source")
    from_run: int | None = Field(None, ge=0, description="every run starts from this source run (default: run r "
                                 "from the source's run r)")


class ModuleSpec(ComponentSpec):
    inputs: dict[str, str] = Field(default_factory=dict,
                                   description="port -> module.port | world.output | prev(module.port)")
    load: LoadSpec | None = Field(None, description="start from another run's learned state: {run: DIR, "
                                  "module: NAME}")
    frozen: bool = Field(False, description="never learns, in any phase (a behaviour trained once and reused)")

    def params(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


class AgentSpec(Strict):
    modules: dict[str, ModuleSpec] = Field(description="named modules, wired by their inputs")
    commands: dict[str, str] = Field(default_factory=dict, description="world command -> module.port")


class StopSpec(Strict):
    """End a run's phase early, judged at each trial end."""

    port: str | None = Field(None, description="module.port read at the trial end")
    metric: str | None = Field(None, description="a per-trial metric")
    below: float | None = None
    above: float | None = None
    for_trials: int = Field(1, ge=1, description="successive trials the condition must hold")

    @model_validator(mode="after")
    def _one_each(self) -> StopSpec:
        if (self.port is None) == (self.metric is None):
            raise ValueError("give exactly one of port or metric")
        if (self.below is None) == (self.above is None):
            raise ValueError("give exactly one of below or above")
        return self


class PhaseSpec(Strict):
    name: str
    trials: int = Field(ge=1)
    max_steps: int | None = Field(None, ge=1)
    learn: bool = True
    deterministic: bool = False
    frozen: list[str] = Field(default_factory=list, description="modules that do not learn in this phase "
                              "(the others learn as learn: says)")
    commands: dict[str, str] = Field(default_factory=dict, description="world command -> module.port for this "
                                     "phase (the others as agent.commands)")
    skip: list[str] = Field(default_factory=list, description="modules that do not step in this phase (nothing "
                            "that steps may read them; their outputs keep their last values)")
    world: dict[str, Any] = Field(default_factory=dict, description="world param overrides")
    modules: dict[str, Any] = Field(default_factory=dict, description="module param overrides for this phase: "
                                    "{module: {param: value}} (animat/dsl/phase_modules.py)")
    streams: Literal["run", "trial"] = Field("run", description="run: each component's random stream runs on "
                                             "through the phase; trial: it restarts at every trial from (run, "
                                             "phase, trial), so trials are alike whatever came before")
    stop: list[StopSpec] = Field(default_factory=list)


class ScheduleSpec(Strict):
    trials: int = Field(1, ge=1, description="trials per run (when no phases are given)")
    max_steps: int = Field(10_000, ge=1, description="transitions before a trial is cut off")
    phases: list[PhaseSpec] = Field(default_factory=list)
    stop: list[StopSpec] = Field(default_factory=list, description="stop criteria of every phase")
    batch: int | None = Field(None, ge=1, description="runs per batch (default: all runs at once)")


BUILTIN_METRICS = ("trial_steps", "trial_return", "trials")
Summary = Literal["mean", "last", "first", "sum", "min", "max", "count", "trials_to", "steps_to",
                  "median", "nanmean", "nanmedian", "nanmax"]  # nan…: over the trials whose value is not NaN


class MetricSpec(Strict):
    """A per-trial measurement; each run's value is ``summary`` over its trials."""

    name: str
    port: str | None = Field(None, description="module.port (a scalar per run) read at each trial end")
    rms: list[str] | None = Field(None, description="[a.port, b.port]: RMS difference at each trial end")
    event: str | None = Field(None, description="a world event counted per trial")
    column: Literal["trial_steps", "trial_return", "truncated"] | None = Field(
        None, description="a built-in per-trial column under another name (e.g. with phase:)")
    summary: Summary | None = Field(None, description="reduce over a run's trials (default: mean)")
    phase: str | None = Field(None, description="only trials of this phase")
    first: int | None = Field(None, ge=1, description="only the first N trials (of the phase)")
    last: int | None = Field(None, ge=1, description="only the last N trials (of the phase) each run recorded")
    criterion: float | None = Field(None, description="summary trials_to / steps_to: the value a trial must reach")

    @field_validator("name")
    @classmethod
    def _plain_name(cls, v: str) -> str:
        """A metric's name may become a file name (a figure's default NN-kind-metric.png): a plain name."""
        from ..filenames import name_problem

        why = name_problem(v)
        if why is not None:
            raise ValueError(f"a metric name may name a figure file in the run directory: {why}")
        return v

    @model_validator(mode="after")
    def _source(self) -> MetricSpec:
        given = [k for k in ("port", "rms", "event", "column") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ValueError("give at most one of port, rms, event, column")
        if not given and self.name not in BUILTIN_METRICS:
            raise ValueError(f"'{self.name}' is not a built-in metric ({', '.join(BUILTIN_METRICS)}); "
                             "give port:, rms:, event: or column:")
        if self.rms is not None and len(self.rms) != 2:
            raise ValueError("rms takes two ports")
        if (self.summary in ("trials_to", "steps_to")) != (self.criterion is not None):
            raise ValueError("summary trials_to / steps_to goes with criterion: (and criterion only with them)")
        return self


def _metric(v: Any) -> Any:
    return {"name": v} if isinstance(v, str) else v


RULE = re.compile(
    r"^\s*(?P<stat>mean|median|sd|min|max|argmin|argmax|ratio)\s*"
    r"(?:(?P<op><=|>=|<|>|==)\s*(?P<num>[-+0-9.eE]+)"
    r"|in\s*(?P<lo>[\[(])\s*(?P<a>[-+0-9.eE]+)\s*,\s*(?P<b>[-+0-9.eE]+)\s*(?P<hi>[\])])"
    r"|(?P<trend>increasing|decreasing))\s*$"
)


class ExpectSpec(Strict):
    """A claim about the results, checked after the run."""

    metric: str
    rule: str = Field(description="'mean >= 0.9', 'median in [80, 120]', 'mean increasing', 'argmin in (0, 1)'")
    where: dict[str, Any] = Field(default_factory=dict, description="sweep param -> value: select cells")
    along: str | None = Field(None, description="a sweep param: the rule reads the curve along it")
    best_over: list[str] = Field(default_factory=list, description="sweep params minimised (best) away")
    best: Literal["min", "max"] = "min"
    versus: dict[str, Any] = Field(default_factory=dict,
                                   description="for 'ratio ...': the cells of the denominator (mean over runs)")
    versus_metric: str | None = Field(None, description="for 'ratio ...': another metric of the same runs "
                                      "as the denominator")
    thesis: str = Field("", description="the published number this claim restates")

    @model_validator(mode="after")
    def _rule(self) -> ExpectSpec:
        m = RULE.match(self.rule)
        if not m:
            raise ValueError(f"cannot read rule '{self.rule}'; expected e.g. 'mean >= 0.9', "
                             "'mean in [0.1, 0.2]', 'mean increasing', 'argmin in (0, 1)'")
        if (m["trend"] or m["stat"] in ("argmin", "argmax")) and not self.along:
            raise ValueError(f"'{self.rule}' compares cells: give along: <sweep param>")
        if (m["stat"] == "ratio") != bool(self.versus or self.versus_metric):
            raise ValueError("a 'ratio' rule needs versus: (cells) or versus_metric: (and only a ratio rule does)")
        return self


def _expect(v: Any) -> Any:
    """Accept the mapping form ``{metric: {mean: ">= 0.9"}}`` beside the list form."""
    if isinstance(v, dict):
        out = []
        for metric, rules in v.items():
            if isinstance(rules, dict):
                out.extend({"metric": metric, "rule": f"{stat} {rule}"} for stat, rule in rules.items())
            else:
                out.append({"metric": metric, "rule": rules})
        return out
    return v


class RecordSpec(Strict):
    port: str = Field(description="module.port or world.output")
    every: Any = Field("trial", description="trial (at trial ends), tick, or N (every N-th step of a trial)")
    runs: list[int] | None = Field(None, description="only these runs (default: all)")
    trials: list[int] | None = Field(None, description="only these trials of a phase (0-based; default: all)")
    phase: str | None = Field(None, description="only this phase")

    @field_validator("every")
    @classmethod
    def _every(cls, v: Any) -> Any:
        if v in ("trial", "tick") or (isinstance(v, int) and not isinstance(v, bool) and v >= 1):
            return v
        raise ValueError("expected trial, tick or a whole number >= 1")


def _record(v: Any) -> Any:
    return {"port": v} if isinstance(v, str) else v


class FigureSpec(BaseModel):
    """A figure: ``kind`` plus the kind's own keys, validated later by the kind's model (one pydantic
    model per kind, :class:`animat.figure.Figure`; the kinds are listed in docs/scenario-language.md)."""

    model_config = ConfigDict(extra="allow")
    kind: str = Field(description="a registered figure kind (animat.figures entry points)")

    def data(self) -> dict[str, Any]:
        return {"kind": self.kind, **(self.model_extra or {})}


NAME = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"
PACKAGE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _plugin(v: str) -> str:
    if not PACKAGE.match(v):
        raise ValueError("expected a top-level package name (an identifier such as my_animat_modules)")
    return v


class ScenarioSpec(Strict):
    """A whole experiment: a world, an agent graph, a schedule, what to measure and claim."""

    name: str = Field(pattern=NAME, description="names the run directory")
    about: str = ""
    seed: int = Field(0, ge=0)
    runs: int = Field(1, ge=1, description="independent runs (seeds), batched")
    world: ComponentSpec
    agent: AgentSpec
    schedule: ScheduleSpec = Field(default_factory=ScheduleSpec)
    metrics: list[Annotated[MetricSpec, BeforeValidator(_metric)]] = Field(default_factory=list)
    expect: Annotated[list[ExpectSpec], BeforeValidator(_expect)] = Field(default_factory=list)
    sweep: dict[str, list[Any]] = Field(default_factory=dict, description="param path -> values (a grid)")
    plugins: list[Annotated[str, AfterValidator(_plugin)]] = Field(
        default_factory=list, description="top-level packages whose classes may be named as package.module:Class")
    record: list[Annotated[RecordSpec, BeforeValidator(_record)]] = Field(default_factory=list)
    figures: list[FigureSpec] = Field(default_factory=list)
    quick: dict[str, Any] = Field(default_factory=dict, description="overrides for --quick runs")
    tune: TuneSpec | None = Field(None, description="animat tune: a search space, objective and budget "
                                  "(docs/tuning.md); animat run ignores it")
    warnings: Literal["show", "ignore"] = Field("show", description="ignore: print none of this scenario's "
                                                "warnings (what is legal but probably a mistake)")
