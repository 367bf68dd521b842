"""``landmark_frames``: way-finding by local allocentric frames (thesis chapter 8; Prescott & Mayhew 1993).

The model (docs/wayfinding.md and docs/literature.md, chapters 7 and 8): with landmarks A, B, C and a
target T seen from one viewpoint in homogeneous egocentric coordinates
X_i = (x_i, y_i, 1), the target's coordinates in the frame ABC are

    β = [X_A X_B X_C]⁻¹ X_T          (Σβ = 1: barycentric)

and from any later viewpoint X′_T = [X′_A X′_B X′_C] β. This is exact, whatever
the viewpoint, when A, B, C are distinct and not collinear.

The network, per batch row (one robot's memory):

- one **landmark unit** per identity, created the first time it is reported;
- one unit per **goal place** (``places`` of them: the world's goal regions, by
  index), learned while the robot stands on the place (``place`` input);
- **β-units**, each linking three landmark units (a frame) to a target unit
  (a landmark or a place) with the stored β.

Learning is online, on every tick with ``learn`` (no batch step). Choices that
the thesis text does not fix (chapters 7–8 are lost) are ours:

- A β-unit is created when four landmarks are in view together: for each landmark
  in view that has fewer than ``per_target`` β-units, one new unit per tick, in a
  frame of three other landmarks in view — the nearest to the target ("groups of
  three nearby cues", thesis ch. 1 summary): triples of the ``candidates`` nearest,
  in order of their summed distance to the target, the first one not yet stored
  for it that passes the shape test. A goal place is a target at the robot's own
  position (0, 0) while the robot stands on it.
- **Near-collinear frames are refused**: a frame's shape is
  q = |det [X_A X_B X_C]| / s², twice its area over its longest side squared
  (0.866 for an equilateral triangle, 0 for collinear points); a frame with
  q < ``min_shape`` is never stored nor used.
- An identity reported twice in one view (look-alike kinds, a misidentification)
  is ambiguous and is ignored in that tick.
- Memory is fixed capacity with ``alive`` masks: ``landmarks`` landmark units
  (default: every identity the arena can show, so that it cannot overflow; a
  given capacity below the arena's identities is a validation error, and one a
  run still overflows stops it with a :class:`~animat.errors.CapacityError`) and
  ``per_target`` × (``landmarks`` + ``places``) β-units. It grows with
  landmarks, never with the arena's area.

Locating the target ``goal`` (every tick): the landmarks in view are known at
chain length 0 (error factor ε = 1, one reading's noise); spreading activation
then proceeds level by level: at level n every β-unit whose three frame
landmarks are known and whose target is not gives an estimate
X_T = Σ βᵢ Xᵢ with ε_T² = Σ βᵢ² (εᵢ² + 1) (the frame's errors propagated, plus
one reading's error in each stored coordinate). A target reached by several
β-units at the same level takes, by ``choose``:

- ``smallest_beta``: the estimate of the unit with the smallest ‖β‖₂ (Prescott's
  rule: less noise amplification); ties to the older unit;
- ``random``: one of them, uniformly (the row's own stream);
- ``weighted``: their average weighted by 1/ε² (ε combined as (Σ 1/ε²)^−½).

**Self-consistency** (``suspect`` > 0; ours, after the thesis's claim that the representation is robust
to a landmark that moves): with more landmarks in view than a frame needs, each stored β-unit whose
frame and target landmarks are all in view predicts where its target should be, X̂_T = Σ βᵢ Xᵢ, against
where it is seen, X_T. A unit disagrees when |X̂_T − X_T| > ``suspect`` · error_scale · √(Σ βᵢ² + 1) (its
predicted sd in metres: the frame's three readings propagated, plus the target's). The landmark whose
checked units mostly disagree (more than half of at least two) is left out of the chain's start, the
units through it are set aside, and so on while one is left that the rest contradict: a moved landmark
is dropped rather than chained from (its stored relations still place it where it was learned, so it can
be reached through the others). The confidence is scaled by the share of checked units that agreed.

The search stops when the goal is known, or after ``max_chain`` levels. That is
``spread: levels`` (breadth-first: the shortest chain wins). ``spread: best_first``
(ours) fixes one target per round instead, the one whose best estimate has the
smallest ε (Dijkstra on ε), so a longer chain of well-shaped frames can win over a
short one that amplifies noise; ``chain`` is then the depth of the chain used, at
most ``max_chain``. On a 30 m layout at 5 % noise (``scenarios/ch8_landmark_frames_range.yaml``,
4 seed sets) it located as many goals as ``levels`` with ``smallest_beta``, over chains about
twice as long, at a median error 4–11 % smaller; with ``weighted`` it located fewer.

Outputs for an arbiter: ``goal`` (the estimate [ahead, left], m), ``bearing`` and
``distance``, ``located`` (it has an estimate), ``confidence`` = 1/(1 + error_scale·ε) (0 when
not located), ``chain`` (the chain length used) and the counts of units.
"""

from __future__ import annotations

import math
from itertools import combinations
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from animat.module import In, Module, Out, Params, StepContext, module

from .capacity import arena_identities, capacity_error, ordinal
from .sensors import ARENA, arena_view


class LandmarkFramesParams(Params):
    landmarks: int | None = Field(None, ge=1, le=100_000, description="landmark units (capacity); default: the "
                                  "arena's number of identities, so that it cannot be exceeded")
    places: int = Field(1, ge=0, le=1000, description="goal-place units: the world's goal places 0 … places−1")
    per_target: int = Field(12, ge=1, le=64, description="most β-units per target (landmark or place)")
    candidates: int = Field(5, ge=3, le=12, description="frames are sought among this many landmarks nearest "
                            "the target")
    min_shape: float = Field(0.1, gt=0.0, le=0.866, description="refuse a frame whose shape |det|/s² is below "
                             "this (collinear: 0, equilateral: 0.866)")
    max_beta: float = Field(3.0, gt=0.0, description="refuse a β-unit whose ‖β‖₂ exceeds this: it would amplify "
                            "the frame's errors that many times (a target far outside a small frame)")
    choose: Literal["smallest_beta", "random", "weighted"] = Field(
        "smallest_beta", description="how estimates of one target at one chain length are combined")
    goal: int = Field(0, ge=0, description="the place the outputs locate")
    max_chain: int = Field(32, ge=1, description="most levels of spreading activation (the longest chain)")
    spread: Literal["levels", "best_first"] = Field(
        "levels", description="levels: breadth-first, every target at the shortest chain length (in β-units) "
        "that reaches it; best_first: one target at a time, the one with the smallest predicted error ε "
        "(Dijkstra on ε), so a longer chain of well-shaped frames wins over a short one that amplifies noise")
    suspect: float = Field(0.0, ge=0.0, description="self-consistency (0: off): a landmark in view whose β-units "
                           "that can be checked (frame and target in view) mostly predict it more than this many "
                           "predicted sds off is left out of the chain's start, worst first; the confidence is "
                           "scaled by the share of checked units that agree (module docstring)")
    locate_while_learning: bool = Field(True, description="search for the goal on learning ticks too (false: a "
                                        "tour whose outputs nothing reads skips the search; outputs: not located)")
    error_scale: float = Field(1.0, gt=0.0, description="metres of error per unit of ε (about one reading's sd: "
                               "the sensor's noise × a typical distance), so that confidence = 1/(1 + error_scale·ε) "
                               "is 1/(1 + predicted metres), commensurable with other way-finders' for an arbiter")


def frame_shape(P: np.ndarray) -> float:
    """q = |det [X_A X_B X_C]| / s² of three points ``P`` (3, 2): twice the area over the longest side squared."""
    det = (P[1, 0] - P[0, 0]) * (P[2, 1] - P[0, 1]) - (P[2, 0] - P[0, 0]) * (P[1, 1] - P[0, 1])
    s2 = max(float(np.sum((P[i] - P[j]) ** 2)) for i, j in ((0, 1), (1, 2), (0, 2)))
    return abs(float(det)) / s2 if s2 > 0.0 else 0.0


def frame_shapes(P: np.ndarray) -> np.ndarray:
    """:func:`frame_shape` of many frames ``P`` (n, 3, 2) at once."""
    e1, e2 = P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]
    det = np.abs(e1[:, 0] * e2[:, 1] - e2[:, 0] * e1[:, 1])
    s2 = np.max(np.stack([(e1 * e1).sum(1), (e2 * e2).sum(1), ((P[:, 2] - P[:, 1]) ** 2).sum(1)]), axis=0)
    return np.divide(det, s2, out=np.zeros_like(det), where=s2 > 0.0)


def _first_of_groups(sorted_groups: np.ndarray) -> np.ndarray:
    """A mask of the first entry of each run of equal values."""
    first = np.empty(len(sorted_groups), bool)
    first[0] = True
    np.not_equal(sorted_groups[1:], sorted_groups[:-1], out=first[1:])
    return first


def beta_of(P: np.ndarray, target: np.ndarray) -> np.ndarray:
    """β = [X_A X_B X_C]⁻¹ X_T for frame points ``P`` (3, 2) and a target (2,), X = (x, y, 1)."""
    M = np.ones((3, 3))
    M[:2, :] = P.T
    return np.linalg.solve(M, np.array([target[0], target[1], 1.0]))


@module("landmark_frames")
class LandmarkFrames(Module):
    """A relational network of landmark units and β-units (thesis ch. 8; Prescott & Mayhew 1993):
    β = [X_A X_B X_C]⁻¹ X_T stored online, targets located by chaining β-units out from the landmarks
    in view (see the module docstring for every choice that is ours)."""

    Params = LandmarkFramesParams
    inputs: ClassVar = {
        "ids": In(("slots",), np.int64, doc="identities in view (landmark_sensor.ids; −1 empty)"),
        "xy": In(("slots", 2), doc="their egocentric positions (landmark_sensor.xy)"),
        "place": In((), np.int64, optional=True, doc="the goal place the robot stands on (world.place; −1 none)"),
    }
    outputs: ClassVar = {
        "goal": Out((2,), doc="estimated position of the goal place in the robot's frame [ahead, left] (m)"),
        "bearing": Out((), doc="its bearing (rad, anticlockwise from ahead)"),
        "distance": Out((), doc="its distance (m)"),
        "located": Out((), np.bool_, doc="an estimate exists"),
        "confidence": Out((), doc="1 / (1 + error_scale·ε), ε the predicted error in readings' noise "
                          "(0: not located)"),
        "chain": Out((), doc="chain length of the estimate: β-units in series (−1: not located)"),
        "units": Out((), doc="β-units stored"),
        "landmark_units": Out((), doc="landmark units stored"),
    }
    state: ClassVar = ("lm_id", "unit_frame", "unit_target", "unit_beta", "unit_alive", "unit_n")
    example: ClassVar = {"params": {"places": 1, "per_target": 2, "landmarks": 8, "choose": "random"},
                         "inputs": {"ids": (4,), "xy": (4, 2)},
                         "world": ARENA}

    def check_against_world(self, world_params) -> list[tuple[str, str]]:
        n = arena_identities(world_params)
        given = self.params.landmarks
        if given is None or n is None or given >= n:
            return []
        return [("landmarks", f"{given} landmark units cannot hold the {n} landmark identities the arena shows; "
                 f"give at least {n}, or leave landmarks out (the default: one unit per identity)")]

    def build(self, ctx) -> None:
        self.agree = 1.0  # this tick's share of checked β-units that agree (suspect > 0)
        view = arena_view(ctx, "landmark_frames")
        p = self.params
        # every identity a landmark_sensor can report (ids or kinds): the default capacity cannot overflow
        idents = len(np.union1d(view.landmark_ids, np.asarray(view.landmark_kinds).ravel()))
        self.idents = max(idents, 1)
        L = p.landmarks if p.landmarks is not None else self.idents
        if p.places and p.goal >= p.places:
            raise ValueError(f"landmark_frames '{self.name}': goal {p.goal} is not one of its {p.places} places")
        B = ctx.batch
        self.run_ids = np.asarray(ctx.runs, np.int64)
        self.trial = np.zeros(B, np.int64)  # replaced by the step context's trial counts (for errors)
        self.L, self.G = L, p.places
        self.U = p.per_target * (L + p.places)
        self.lm_id = np.full((B, L), -1, np.int64)  # identity of each landmark unit; −1: not alive
        self.unit_frame = np.zeros((B, self.U, 3), np.int64)  # landmark-unit indices of A, B, C
        self.unit_target = np.full((B, self.U), -1, np.int64)  # node: landmark unit, or L + place
        self.unit_beta = np.zeros((B, self.U, 3))
        self.unit_alive = np.zeros((B, self.U), bool)
        self.unit_n = np.zeros((B, self.U))  # views each β-unit has averaged

    # ------------------------------------------------------------------ memory

    def _node(self, b: int, ident: int, create: bool) -> int:
        """The landmark unit of ``ident`` in row ``b`` (−1 if none and not ``create``)."""
        ids = self.lm_id[b]
        hit = np.flatnonzero(ids == ident)
        if len(hit):
            return int(hit[0])
        if not create:
            return -1
        free = np.flatnonzero(ids < 0)
        if not len(free):
            raise capacity_error(self, "landmarks", self.L, f"saw a {ordinal(self.L + 1)} landmark identity "
                                 f"({ident})", int(self.run_ids[b]), int(self.trial[b]), self.idents,
                                 "one unit per identity the arena's landmarks show: leave landmarks out for that")
        ids[free[0]] = ident
        return int(free[0])

    def _view(self, b: int, ids: np.ndarray, xy: np.ndarray, create: bool) -> tuple[np.ndarray, np.ndarray]:
        """(nodes, positions) of the identities in view once each (one seen twice is ambiguous: dropped)."""
        seen = ids >= 0
        vals, counts = np.unique(ids[seen], return_counts=True)
        single = set(vals[counts == 1].tolist())
        nodes, pos = [], []
        for k in np.flatnonzero(seen):
            ident = int(ids[k])
            if ident in single:
                n = self._node(b, ident, create)
                if n >= 0:
                    nodes.append(n)
                    pos.append(xy[k])
        return np.array(nodes, np.int64), np.array(pos, np.float64).reshape(-1, 2)

    def _store(self, b: int, target: int, nodes: np.ndarray, pos: np.ndarray, at: np.ndarray) -> None:
        """One new β-unit for ``target`` (at egocentric ``at``) in a frame of the nearest landmarks in view."""
        p = self.params
        alive, tgt = self.unit_alive[b], self.unit_target[b]
        mine = alive & (tgt == target)
        if mine.sum() >= p.per_target:
            return
        stored = {tuple(sorted(f)) for f in self.unit_frame[b][mine].tolist()}
        others = np.flatnonzero(nodes != target)
        if len(others) < 3:
            return
        facing = others[(pos[others] - at) @ (-at) > 0.0]  # on the target's side that faces the robot
        if len(facing) >= 3:
            others = facing
        d = np.hypot(*(pos[others] - at).T)
        near = others[np.argsort(d, kind="stable")[: p.candidates]]
        dist = dict(zip(near.tolist(), np.hypot(*(pos[near] - at).T).tolist()))
        triples = sorted(combinations(near.tolist(), 3), key=lambda t: (sum(dist[i] for i in t), t))
        for t in triples:
            frame = nodes[list(t)]
            if tuple(sorted(frame.tolist())) in stored:
                continue
            P = pos[list(t)]
            if frame_shape(P) < p.min_shape:
                continue
            beta = beta_of(P, at)
            if float(np.sqrt(beta @ beta)) > p.max_beta:
                continue
            free = np.flatnonzero(~alive)
            u = int(free[0])  # capacity per_target × targets: a free unit always exists
            self.unit_frame[b, u] = frame
            self.unit_target[b, u] = target
            self.unit_beta[b, u] = beta
            self.unit_n[b, u] = 1.0
            alive[u] = True
            return

    def _refine(self, b: int, nodes: np.ndarray, pos: np.ndarray, targets: dict[int, np.ndarray]) -> None:
        """Every stored β-unit whose frame and target are in view learns: β ← β + (β_seen − β)/n, the running
        mean of what it has seen (a linear unit's delta rule with rate 1/n)."""
        alive = self.unit_alive[b]
        if not alive.any():
            return
        slot = np.full(self.L + self.G, -1)
        slot[nodes] = np.arange(len(nodes))
        frame, tgt = self.unit_frame[b], self.unit_target[b]
        has = np.zeros(self.L + self.G, bool)
        at = np.zeros((self.L + self.G, 2))
        for n, xy in targets.items():
            has[n], at[n] = True, xy
        us = np.flatnonzero(alive & (slot[frame] >= 0).all(axis=1) & has[np.maximum(tgt, 0)])
        if not len(us):
            return
        P = pos[slot[frame[us]]]  # (n, 3, 2)
        ok = frame_shapes(P) >= self.params.min_shape
        us, P = us[ok], P[ok]
        if not len(us):
            return
        M = np.ones((len(us), 3, 3))
        M[:, :2, :] = P.transpose(0, 2, 1)
        X = np.ones((len(us), 3, 1))
        X[:, :2, 0] = at[tgt[us]]
        seen = np.linalg.solve(M, X)[:, :, 0]
        n = self.unit_n[b]
        n[us] += 1.0
        self.unit_beta[b, us] += (seen - self.unit_beta[b, us]) / n[us, None]

    def _learn(self, b: int, ids: np.ndarray, xy: np.ndarray, place: int) -> None:
        nodes, pos = self._view(b, ids, xy, create=True)
        targets = {int(n): pos[i] for i, n in enumerate(nodes)}
        if 0 <= place < self.G:
            targets[self.L + place] = np.zeros(2)
        if len(nodes) >= 3:
            self._refine(b, nodes, pos, targets)
        if len(nodes) >= 4:
            for i in range(len(nodes)):
                self._store(b, int(nodes[i]), nodes, pos, pos[i])
        if 0 <= place < self.G and len(nodes) >= 3:
            self._store(b, self.L + place, nodes, pos, np.zeros(2))

    # ------------------------------------------------------------------ recall

    def locate(self, b: int, ids: np.ndarray, xy: np.ndarray, target: int,
               trace: dict[int, list[int]] | None = None) -> tuple[np.ndarray, float, int]:
        """(position [ahead, left], ε, chain length) of node ``target`` in row ``b`` by spreading activation
        from the landmarks in view; (NaN, inf, −1) when it cannot be reached. ``trace``, when given, gets
        for each node reached through β-units the units its estimate came from (one, or a weighted group)."""
        p = self.params
        N = self.L + self.G
        known = np.zeros(N, bool)
        where = np.zeros((N, 2))
        err = np.full(N, np.inf)
        nodes, pos = self._view(b, ids, xy, create=False)
        if p.suspect > 0.0:
            nodes, pos, self.agree = self._drop_suspects(b, nodes, pos)
        known[nodes], where[nodes], err[nodes] = True, pos, 1.0
        if known[target]:
            return where[target].copy(), 1.0, 0
        alive = self.unit_alive[b]
        frame, tgt, beta = self.unit_frame[b], self.unit_target[b], self.unit_beta[b]
        depth = np.full(N, -1, np.int64)
        depth[nodes] = 0
        best_first = p.spread == "best_first"
        rounds = N if best_first else p.max_chain
        for level in range(1, rounds + 1):
            ready = alive & known[frame].all(axis=1) & ~known[np.maximum(tgt, 0)]
            if best_first:
                ready &= depth[frame].max(axis=1) < p.max_chain
            us = np.flatnonzero(ready)
            if not len(us):
                break
            bu = beta[us]
            est = np.einsum("uk,ukd->ud", bu, where[frame[us]])
            e2 = np.einsum("uk,uk->u", bu * bu, err[frame[us]] ** 2 + 1.0)
            targets = tgt[us]
            order = np.argsort(targets, kind="stable")  # by target, then unit index (older first)
            targets, est, e2, bu, us = targets[order], est[order], e2[order], bu[order], us[order]
            step = np.empty(len(targets), bool)
            step[0] = True
            np.not_equal(targets[1:], targets[:-1], out=step[1:])
            firsts = np.flatnonzero(step)
            group = np.cumsum(step) - 1
            uniq = targets[firsts]
            below = depth[frame[us]].max(axis=1)  # each unit's deepest frame landmark
            if p.choose == "weighted":
                w = 1.0 / e2
                wsum = np.bincount(group, weights=w)
                cand = np.stack([np.bincount(group, weights=w * est[:, 0]) / wsum,
                                 np.bincount(group, weights=w * est[:, 1]) / wsum], axis=1)
                cerr = np.sqrt(1.0 / wsum)
                cdepth = np.zeros(len(uniq), np.int64)
                np.maximum.at(cdepth, group, below + 1)
                used = [us[group == g].tolist() for g in range(len(uniq))] if trace is not None else None
            else:
                if p.choose == "smallest_beta":
                    norm = np.einsum("uk,uk->u", bu, bu)
                    pick = np.lexsort((np.arange(len(norm)), norm, group))  # smallest ‖β‖ first in each group
                    pick = pick[_first_of_groups(group[pick])]
                else:
                    sizes = np.diff(np.append(firsts, len(targets)))
                    draw = self.rng.generator(b).random(len(uniq))
                    pick = firsts + np.minimum((draw * sizes).astype(np.int64), sizes - 1)
                cand, cerr, cdepth = est[pick], np.sqrt(e2[pick]), below[pick] + 1
                used = [[u] for u in us[pick].tolist()] if trace is not None else None
            # levels: every target reached at this chain length is fixed; best_first: only the one with the
            # smallest predicted error (Dijkstra on ε), so a long well-shaped chain beats a short amplifying one
            fix = np.arange(len(uniq)) if not best_first else np.array([int(np.argmin(cerr))])
            done = uniq[fix]
            where[done], err[done] = cand[fix], cerr[fix]
            depth[done] = level if not best_first else cdepth[fix]
            if trace is not None:
                trace.update(zip(done.tolist(), (used[i] for i in fix.tolist())))
            known[done] = True
            if known[target]:
                return where[target].copy(), float(err[target]), int(depth[target])
        return np.full(2, np.nan), math.inf, -1

    def _drop_suspects(self, b: int, nodes: np.ndarray, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """The landmarks in view less those the view's own β-units contradict, and the share of checked
        units that agree (module docstring: self-consistency)."""
        p = self.params
        if len(nodes) < 4:
            return nodes, pos, 1.0
        N = self.L + self.G
        inview = np.zeros(N, bool)
        inview[nodes] = True
        at = np.zeros((N, 2))
        at[nodes] = pos
        frame, tgt, beta = self.unit_frame[b], self.unit_target[b], self.unit_beta[b]
        check = self.unit_alive[b] & (tgt >= 0) & (tgt < self.L) & inview[np.maximum(tgt, 0)] \
            & inview[frame].all(axis=1)
        us = np.flatnonzero(check)
        if not len(us):
            return nodes, pos, 1.0
        predicted = np.einsum("uk,ukd->ud", beta[us], at[frame[us]])
        sd = p.error_scale * np.sqrt((beta[us] ** 2).sum(axis=1) + 1.0)  # the frame's readings and the target's
        bad = np.hypot(*(predicted - at[tgt[us]]).T) > p.suspect * sd
        members = np.concatenate([frame[us], tgt[us][:, None]], axis=1)
        live = np.ones(len(us), bool)
        dropped = np.zeros(N, bool)
        while live.any():
            involved = np.bincount(members[live].ravel(), minlength=N)
            wrong = np.bincount(members[live & bad].ravel(), minlength=N)
            share = np.where(involved >= 2, wrong / np.maximum(involved, 1), 0.0)
            worst = int(np.argmax(share))
            if share[worst] <= 0.5:
                break
            dropped[worst] = True  # the worst first: the units through it no longer accuse the others
            live &= ~(members == worst).any(axis=1)
        keep = ~dropped[nodes]
        return nodes[keep], pos[keep], float(1.0 - bad.mean())

    def known_in_view(self, b: int, ids: np.ndarray, xy: np.ndarray) -> np.ndarray:
        """The landmark units this view gives (chain length 0): each identity in view once, with a unit."""
        return self._view(b, ids, xy, create=False)[0]

    def chain_units(self, b: int, ids: np.ndarray, xy: np.ndarray, target: int) -> list[int]:
        """The β-units whose estimates the location of node ``target`` from this view was built from: the
        units that gave the target, then those that gave their frames' landmarks, back to the landmarks in
        view (empty when it is in view or cannot be reached). For figures (it searches as :meth:`locate`)."""
        trace: dict[int, list[int]] = {}
        self.locate(b, ids, xy, target, trace)
        chain: list[int] = []
        todo = [target]
        while todo:
            for u in trace.pop(todo.pop(), []):
                chain.append(u)
                todo.extend(self.unit_frame[b, u].tolist())
        return chain

    # ------------------------------------------------------------------ the tick

    def step(self, x, ctx: StepContext):
        p, out, active = self.params, self.out, ctx.active
        ids, xy = x["ids"], x["xy"]
        place = x["place"] if "place" in x else None
        target = self.L + p.goal if self.G else -1
        self.trial = ctx.trial
        for b in np.flatnonzero(active):
            if ctx.learn:
                self._learn(b, ids[b], xy[b], int(place[b]) if place is not None else -1)
            self.agree = 1.0
            if target >= 0 and (p.locate_while_learning or not ctx.learn):
                g, e, n = self.locate(b, ids[b], xy[b], target)
            else:
                g, e, n = np.full(2, np.nan), math.inf, -1
            ok = n >= 0
            out["goal"][b] = g if ok else 0.0
            out["bearing"][b] = math.atan2(g[1], g[0]) if ok else 0.0
            out["distance"][b] = math.hypot(g[0], g[1]) if ok else 0.0
            out["located"][b] = ok
            out["confidence"][b] = self.agree / (1.0 + p.error_scale * e) if ok else 0.0
            out["chain"][b] = n
            out["units"][b] = self.unit_alive[b].sum()
            out["landmark_units"][b] = (self.lm_id[b] >= 0).sum()
        return out
