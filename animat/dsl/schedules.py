"""Numbers that change over training: ``0.1``, ``{linear: [0.5, 0.0], over: 40000}``,
``{exponential: [0.5, 0.005], over: 1000, per: trial}``.

A schedule is evaluated per run, at that run's count of learning steps (or trials),
so runs that advance at different speeds anneal independently.
"""

from __future__ import annotations

import functools
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, PlainSerializer


class Schedule(BaseModel):
    """A value as a function of the count of learning steps (``per: step``) or trials."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    kind: Literal["constant", "linear", "exponential"] = "constant"
    start: float
    end: float | None = None
    over: int = Field(1, ge=1)
    per: Literal["step", "trial"] = "step"

    @property
    def constant(self) -> bool:
        return self.kind == "constant"

    def at(self, t: np.ndarray | int, out: np.ndarray | None = None) -> float | np.ndarray:
        """Value after ``t`` counts (an array gives one value per run); with ``out`` (one row per entry
        of a 1-D ``t``) the values are written there and ``out`` is returned."""
        if self.kind == "constant":
            if out is None:
                return self.start
            out[...] = self.start
            return out
        if self.kind == "linear":
            rows = t if isinstance(t, np.ndarray) and t.ndim == 1 else np.asarray(t).ravel()
            dest = np.empty(rows.shape[0]) if out is None else out
            start = self.start  # a float, or one value per row (animat/row_params.py)
            per_row = isinstance(start, np.ndarray)
            _linear()(0.0 if per_row else start, start if per_row else _ONE_START, self.end, self.over, rows, dest)
            if rows is t:
                return dest
            return float(dest[0]) if np.ndim(t) == 0 else dest.reshape(np.shape(t))
        frac = np.minimum(np.asarray(t, dtype=float) / self.over, 1.0)
        value = self.start * (self.end / self.start) ** frac
        if out is None:
            return value
        out[...] = value
        return out

    def now(self, ctx, out: np.ndarray | None = None) -> float | np.ndarray:
        """The value for each run at this tick (``ctx``: the step context's counters), written into
        ``out`` (B,) when given."""
        if self.kind == "constant" and out is None:
            return self.start
        return self.at(ctx.count(self.per), out)

    def bounds(self) -> tuple[float, float]:
        vals = [self.start] + ([] if self.end is None else [self.end])
        return min(vals), max(vals)


_ONE_START = np.empty(0)  # no per-row starts: the schedule's one start serves every row


@functools.cache
def _linear():
    """The compiled linear schedule, imported on first use (validating a file never imports numba)."""
    from .schedules_kernels import linear

    return linear


_FORMS = "a number, {linear: [start, end], over: N} or {exponential: [start, end], over: N}"


def _parse(value: Any) -> Any:
    if isinstance(value, Schedule):
        return value
    if isinstance(value, bool):
        raise ValueError(f"expected {_FORMS}")
    if isinstance(value, (int, float)):
        return {"kind": "constant", "start": float(value)}
    if isinstance(value, dict):
        kinds = [k for k in ("linear", "exponential") if k in value]
        extra = set(value) - {"linear", "exponential", "over", "per"}
        if len(kinds) != 1 or extra or "over" not in value:
            raise ValueError(f"expected {_FORMS}")
        ends = value[kinds[0]]
        if not (isinstance(ends, list) and len(ends) == 2
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in ends)):
            raise ValueError(f"expected {kinds[0]}: [start, end] with two numbers")
        if kinds[0] == "exponential" and (ends[0] <= 0 or ends[1] <= 0):
            raise ValueError("an exponential schedule needs positive start and end")
        out = {"kind": kinds[0], "start": float(ends[0]), "end": float(ends[1]), "over": value["over"]}
        if "per" in value:
            out["per"] = value["per"]
        return out
    raise ValueError(f"expected {_FORMS}")


def _dump(s: Schedule) -> Any:
    if s.kind == "constant":
        return s.start
    out: dict[str, Any] = {s.kind: [s.start, s.end], "over": s.over}
    if s.per != "step":
        out["per"] = s.per
    return out


def rate(ge: float | None = None, le: float | None = None) -> Any:
    """A schedule-valued param type whose every value lies in ``[ge, le]``."""

    def check(s: Schedule) -> Schedule:
        lo, hi = s.bounds()
        if ge is not None and lo < ge:
            raise ValueError(f"values should be >= {ge}")
        if le is not None and hi > le:
            raise ValueError(f"values should be <= {le}")
        return s

    from pydantic import AfterValidator

    return Annotated[Schedule, BeforeValidator(_parse), AfterValidator(check),
                     PlainSerializer(_dump, return_type=Any)]


Rate = rate(ge=0.0)
