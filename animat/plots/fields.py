"""Receptive fields of GBF units as ellipses (thesis figs. 4.6, 4.7, 4.11, 4.13) and the output
map of an immediate task over its input box (fig. 4.12), from recorded probes."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from ..figure import Figure, FigureContext
from .curves import _save, cell_label


def _rows(probes: dict, key: str, run: int, phase: int | None) -> dict[str, np.ndarray] | None:
    if f"{key}/value" not in probes:
        return None
    keep = probes[f"{key}/run"] == run
    if phase is not None:
        keep &= probes[f"{key}/phase"] == phase
    return {k: probes[f"{key}/{k}"][keep] for k in ("phase", "trial", "step", "value")}


def _prefixes(scenario) -> list[tuple[str, dict]]:
    return [(f"cell{c}/", p) for c, p in enumerate(scenario.cells)] if scenario.cells else [("", {})]


def _phase(scenario, f) -> int | None:
    names = [p.name for p in scenario.spec.schedule.phases] or ["main"]
    return names.index(f.phase) if f.phase else None


def _project(centre: np.ndarray, info: np.ndarray, dims: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """A unit's centre and information matrix marginalised onto two input dimensions."""
    if len(centre) == 2 and dims == [0, 1]:
        return centre, info
    cov = np.linalg.inv(info)[np.ix_(dims, dims)]
    return centre[dims], np.linalg.inv(cov)


def _ellipse(ax, centre, info, color, alpha=0.35) -> None:
    from matplotlib.patches import Ellipse

    cov = np.linalg.inv(info)
    vals, vecs = np.linalg.eigh(cov)
    vals = np.maximum(vals, 1e-12)
    angle = np.degrees(np.arctan2(vecs[1, -1], vecs[0, -1]))
    ax.add_patch(Ellipse(centre, 2 * np.sqrt(vals[-1]), 2 * np.sqrt(vals[0]), angle=angle,
                         facecolor=color, edgecolor="k", alpha=alpha, lw=0.8))


def receptive_fields(scenario, probes: dict, f, path: Path) -> None:
    """One panel per chosen trial (and row per sweep cell): each unit's 1-sd ellipse, shaded by its
    output probability σ(w_i) when ``weights`` is given, over the recorded input points. With more
    than two inputs, ``dims`` picks the plane: a unit's field there is its marginal (the 2×2 block
    of H⁻¹), i.e. the shadow of the Gaussian, not a slice through it."""
    import matplotlib.pyplot as plt

    dims = list(f.dims) if f.dims else [0, 1]

    phase = _phase(scenario, f)
    prefixes = _prefixes(scenario)
    first = _rows(probes, prefixes[0][0] + f.centres, f.run, phase)
    trials = f.at or ([int(first["trial"][-1])] if first is not None and len(first["trial"]) else [0])
    fig, axes = plt.subplots(len(prefixes), len(trials), figsize=(3.6 * len(trials), 3.6 * len(prefixes)),
                             squeeze=False)
    cmap = plt.get_cmap("coolwarm")
    for r, (prefix, params) in enumerate(prefixes):
        cen, inf = _rows(probes, prefix + f.centres, f.run, phase), _rows(probes, prefix + f.info, f.run, phase)
        wts = _rows(probes, prefix + f.weights, f.run, phase) if f.weights else None
        pts = _rows(probes, prefix + f.points, f.run, phase) if f.points else None
        for k, trial in enumerate(trials):
            ax = axes[r][k]
            if pts is not None and len(pts["value"]):
                shown = pts["value"][pts["trial"] <= trial][-3000:]
                ax.scatter(shown[:, dims[0]], shown[:, dims[1]], s=2, c="0.6", lw=0)
            if cen is not None and len(cen["trial"]):
                i = int(np.searchsorted(cen["trial"], trial, side="right")) - 1
                i = max(i, 0)
                span = []
                w_all = wts["value"][i] if wts is not None else None
                if w_all is None:
                    ps = np.full(cen["value"].shape[1], 0.5)
                elif f.shade == "signed":  # 0.5 ± w/(2 max|w|): weights of any scale, e.g. an ASE's
                    ps = 0.5 + 0.5 * w_all / (float(np.abs(w_all).max()) or 1.0)
                else:  # σ(w) in its tanh form, which cannot overflow
                    ps = 0.5 * (1.0 + np.tanh(0.5 * w_all))
                for m in range(cen["value"].shape[1]):
                    p = ps[m]
                    c, info = _project(cen["value"][i][m], inf["value"][i][m], dims)
                    _ellipse(ax, c, info, cmap(p))
                    span.append((c, np.sqrt(np.diag(np.linalg.inv(info)))))
                    if w_all is not None:
                        ax.text(*c, f"{p:.2f}" if f.shade == "sigmoid" else f"{w_all[m]:.3g}", fontsize=7,
                                ha="center", va="center")
                ax.set_title(f"trial {int(cen['trial'][i]) + 1}"
                             + (" — " + cell_label(params, scenario.spec.sweep)
                                if params else ""), fontsize=8)
            lo, hi = scenario.world_params.model_dump().get("low"), scenario.world_params.model_dump().get("high")
            if f.ranges:  # the scenario's frame
                ax.set_xlim(*f.ranges[0])
                ax.set_ylim(*f.ranges[1])
            elif lo and hi:
                ax.set_xlim(lo[dims[0]], hi[dims[0]])
                ax.set_ylim(lo[dims[1]], hi[dims[1]])
                ax.set_aspect("equal")
            elif cen is not None and len(cen["trial"]):  # no input box: frame the fields (±2 sd)
                c, sd = np.array([a for a, _ in span]), np.array([b for _, b in span])
                ax.set_xlim((c[:, 0] - 2 * sd[:, 0]).min(), (c[:, 0] + 2 * sd[:, 0]).max())
                ax.set_ylim((c[:, 1] - 2 * sd[:, 1]).min(), (c[:, 1] + 2 * sd[:, 1]).max())
            if f.labels:
                ax.set_xlabel(f.labels[0])
                ax.set_ylabel(f.labels[1])
    fig.suptitle(f.title or f"{scenario.name}: receptive fields (run {f.run})")
    fig.tight_layout()  # axis labels of one row clear the titles of the next
    _save(fig, path)


def output_map(scenario, probes: dict, f, path: Path) -> None:
    """The recorded output at each recorded input (e.g. the test grid), as an image."""
    import matplotlib.pyplot as plt

    phase = _phase(scenario, f)
    prefixes = _prefixes(scenario)
    fig, axes = plt.subplots(1, len(prefixes), figsize=(4.0 * len(prefixes), 4.0), squeeze=False)
    for k, (prefix, params) in enumerate(prefixes):
        pts, out = _rows(probes, prefix + f.points, f.run, phase), _rows(probes, prefix + f.output, f.run, phase)
        ax = axes[0][k]
        if pts is not None and out is not None and len(pts["value"]):
            ax.scatter(pts["value"][:, 0], pts["value"][:, 1], c=np.ravel(out["value"]), s=4, marker="s",
                       cmap="gray_r", vmin=0, vmax=1, lw=0)
        ax.set_aspect("equal")
        ax.set_title(cell_label(params, scenario.spec.sweep) or "output", fontsize=8)
    fig.suptitle(f.title or f"{scenario.name}: output over the inputs (run {f.run})")
    _save(fig, path)


class ReceptiveFields(Figure):
    """GBF units' receptive fields as ellipses at recorded trials (thesis figs. 4.6, 4.7, 4.11, 4.13)."""

    kind: Literal["receptive_fields"]
    source: ClassVar[str] = "probes"
    centres: str = Field(description="recorded (M, N) centres port")
    info: str = Field(description="recorded (M, N, N) information matrices port")
    weights: str | None = Field(None, description="recorded (M,) output weights (shown as σ(w))")
    points: str | None = Field(None, description="recorded input points drawn behind")
    run: int = Field(0, ge=0, description="which run to draw")
    at: list[int] = Field(default_factory=list, description="trials to draw (default: the last)")
    phase: str | None = Field(None, description="only probes of this phase")
    shade: Literal["sigmoid", "signed"] = Field(
        "sigmoid", description="colour each unit by σ(w) (a logistic output), or by w/max|w| "
        "(weights of any scale, e.g. an ASE's), labelled with w")
    dims: list[int] = Field(default_factory=list, description="the two input dimensions to project on "
                            "(default [0, 1])")
    ranges: list[list[float]] = Field(default_factory=list, description="the axes' [low, high] (default: the "
                                      "world's box, or the fields ±2 sd)")
    labels: list[str] = Field(default_factory=list, description="the two axis labels")

    @model_validator(mode="after")
    def _two_ranges(self) -> ReceptiveFields:
        if self.ranges and (len(self.ranges) != 2 or any(len(r) != 2 for r in self.ranges)):
            raise ValueError("a receptive_fields figure's ranges are two [low, high] pairs")
        return self

    def check(self, ctx: FigureContext) -> None:
        if self.dims:
            shape = ctx.port(self.centres, ctx.path + ("centres",))
            if shape is not None and (len(self.dims) != 2 or len(shape) != 2
                                      or any(not 0 <= d < shape[-1] for d in self.dims)):
                n = shape[-1] if shape else 0
                ctx.problem(("dims",), f"two of the {n} input dimensions of '{self.centres}' expected")
        for key in ("centres", "info", "weights", "points"):
            ctx.recorded_port(getattr(self, key), (key,))
        ctx.phase(self.phase)

    def draw(self, scenario, data, path: Path) -> None:
        receptive_fields(scenario, data, self, path)


class OutputMap(Figure):
    """An immediate task's recorded output at each recorded input over its input box (thesis fig. 4.12)."""

    kind: Literal["output_map"]
    source: ClassVar[str] = "probes"
    points: str = Field(description="the recorded inputs")
    output: str = Field(description="the recorded output at each input")
    run: int = Field(0, ge=0, description="which run to draw")
    phase: str | None = Field(None, description="only probes of this phase")

    def check(self, ctx: FigureContext) -> None:
        ctx.recorded_port(self.points, ("points",))
        ctx.recorded_port(self.output, ("output",))
        ctx.phase(self.phase)

    def draw(self, scenario, data, path: Path) -> None:
        output_map(scenario, data, self, path)
