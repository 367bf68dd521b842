"""Vectorised ray casting against a pymunk space's static shapes.

``Space.segment_query_first(a, b, 0, filter)`` costs a Python call per ray; a range finder
with N rays over B runs makes B·N of them a tick. :class:`StaticRays` answers the same
question for every ray of every row in one compiled call (numba, cached on disk): the
fraction α ∈ [0, 1] of each segment a→b before the first static shape it meets, 1.0 on a
miss. The dynamics (the robot, contacts, ``Space.step``) stay with pymunk. (A numpy version
over (rows, rays, shapes) arrays was slower than pymunk at B = 8, 16 rays: about 80 calls on
arrays of a few thousand elements.)

It follows Chipmunk's own tests (pymunk 7 bundles Chipmunk 7, ``cpShape.c`` and
``cpPolyShape.c``) operation for operation, so that α comes out as pymunk's (the tests ask
for 1e-12 and see equality):

- every query first asks whether ``a`` itself lies in (or on) the shape: then α = 0;
- circle (centre c, radius r): the smaller root t of |a + t(b − a) − c| = r, kept when
  0 ≤ t ≤ 1;
- segment (a_s, b_s, normal n, radius r): the crossing of the side facing ``a``, moved out
  by r, kept when the ray passes between the ends; otherwise (r > 0) the end caps as
  circles of radius r;
- convex polygon (vertices v_i, outward normals n_i): for each edge whose outer side holds
  ``a``, the crossing t = d / (a·n − b·n) when 0 ≤ t ≤ 1 and the crossing lies on the edge;
  the last such edge counts, as in Chipmunk; a rounded polygon adds its corners as circles.

The query's first hit is the least α over the shapes (a hit at α = 1 is a miss, as
``segment_query_first`` reports only α < 1). Shapes on bodies other than the static body
(the robot) are never hit.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pymunk

_TINY = np.finfo(np.float64).tiny  # Chipmunk's CPFLOAT_MIN, added to a length before dividing by it
_JIT = {"cache": True, "nogil": True}  # no fastmath: every operation as written, in Chipmunk's order


@numba.njit(**_JIT)
def _circle(ax, ay, bx, by, cx, cy, r):
    """CircleSegmentQuery (query radius 0): t where a→b enters the circle, 1.0 on a miss."""
    dax, day, dbx, dby = ax - cx, ay - cy, bx - cx, by - cy
    aa = dax * dax + day * day
    ab = dax * dbx + day * dby
    bb = dbx * dbx + dby * dby
    qa = aa - 2.0 * ab + bb
    qb = ab - aa
    det = qb * qb - qa * (aa - r * r)
    if det >= 0.0:
        t = (-qb - math.sqrt(det)) / qa
        if 0.0 <= t and t <= 1.0:
            return t
    return 1.0


@numba.njit(**_JIT)
def _closest(px, py, ax, ay, bx, by):
    """|p − q|, q the point of segment a–b nearest p (cpClosetPointOnSegment)."""
    dx, dy = ax - bx, ay - by
    t = (dx * (px - bx) + dy * (py - by)) / (dx * dx + dy * dy)
    t = min(max(t, 0.0), 1.0)
    ex, ey = px - (bx + dx * t), py - (by + dy * t)
    return math.sqrt(ex * ex + ey * ey)


@numba.njit(**_JIT)
def _segment(ax, ay, bx, by, s):
    """cpSegmentShapeSegmentQuery for s = (a_x, a_y, b_x, b_y, n_x, n_y, r)."""
    sax, say, sbx, sby, nx, ny, r = s[0], s[1], s[2], s[3], s[4], s[5], s[6]
    d = (sax - ax) * nx + (say - ay) * ny
    fnx, fny = (-nx, -ny) if d > 0.0 else (nx, ny)
    offx, offy = fnx * r - ax, fny * r - ay
    dx, dy = bx - ax, by - ay
    ca = dx * (say + offy) - dy * (sax + offx)
    cb = dx * (sby + offy) - dy * (sbx + offx)
    if ca * cb <= 0.0:
        d_off = d + (-r if d > 0.0 else r)
        ad = -d_off
        bd = (dx * nx + dy * ny) - d_off
        if ad * bd < 0.0:
            return ad / (ad - bd)
        return 1.0
    if r != 0.0:
        return min(_circle(ax, ay, bx, by, sax, say, r), _circle(ax, ay, bx, by, sbx, sby, r))
    return 1.0


@numba.njit(**_JIT)
def _poly(ax, ay, bx, by, v, n, count, r):
    """cpPolyShapeSegmentQuery: the last edge whose outer side holds a and which a→b crosses; corners
    as circles of radius r when r > 0."""
    t_hit = 1.0
    for i in range(count):
        nx, ny = n[i, 0], n[i, 1]
        an = ax * nx + ay * ny
        d = an - (v[i, 0] * nx + v[i, 1] * ny) - r
        if d < 0.0:
            continue
        div = an - (bx * nx + by * ny)
        if div < 10e-6 and div > -10e-6:
            continue
        t = d / div
        if t < 0.0 or 1.0 < t:
            continue
        px, py = ax * (1.0 - t) + bx * t, ay * (1.0 - t) + by * t
        dt = nx * py - ny * px
        j = (i - 1 + count) % count
        if nx * v[j, 1] - ny * v[j, 0] <= dt and dt <= nx * v[i, 1] - ny * v[i, 0]:
            t_hit = t
    if r > 0.0:
        for i in range(count):
            c = _circle(ax, ay, bx, by, v[i, 0], v[i, 1], r)
            if c < t_hit:
                t_hit = c
    return t_hit


@numba.njit(**_JIT)
def _poly_holds(px, py, v, n, count, r):
    """The point query of cpShapeSegmentQuery: is p inside the polygon or within r of its outline?"""
    outside = False
    near = math.inf
    for i in range(count):
        j = (i - 1 + count) % count
        outside = outside or (n[i, 0] * (px - v[i, 0]) + n[i, 1] * (py - v[i, 1]) > 0.0)
        near = min(near, _closest(px, py, v[j, 0], v[j, 1], v[i, 0], v[i, 1]))
    return (not outside) or near - r <= 0.0


@numba.njit(**_JIT)
def _cast(rows, a, b, circ, nc, seg, ns, pv, pn, pcount, prad, npoly, out):
    for i in range(len(rows)):
        row = rows[i]
        ax, ay = a[i, 0], a[i, 1]
        # a start inside (or on) a shape hits it at once: α = 0 for every ray of the row
        start_inside = False
        for k in range(nc[row]):
            ex, ey = ax - circ[row, k, 0], ay - circ[row, k, 1]
            start_inside = start_inside or math.sqrt(ex * ex + ey * ey) - circ[row, k, 2] <= 0.0
        for k in range(ns[row]):
            s = seg[row, k]
            start_inside = start_inside or _closest(ax, ay, s[0], s[1], s[2], s[3]) - s[6] <= 0.0
        for k in range(npoly[row]):
            start_inside = start_inside or _poly_holds(ax, ay, pv[row, k], pn[row, k], pcount[row, k], prad[row, k])
        for j in range(b.shape[1]):
            if start_inside:
                out[i, j] = 0.0
                continue
            bx, by = b[i, j, 0], b[i, j, 1]
            best = 1.0
            for k in range(nc[row]):
                best = min(best, _circle(ax, ay, bx, by, circ[row, k, 0], circ[row, k, 1], circ[row, k, 2]))
            for k in range(ns[row]):
                best = min(best, _segment(ax, ay, bx, by, seg[row, k]))
            for k in range(npoly[row]):
                best = min(best, _poly(ax, ay, bx, by, pv[row, k], pn[row, k], pcount[row, k], prad[row, k]))
            out[i, j] = best


class StaticRays:
    """The static shapes of one pymunk space per row, and segment queries against all of them at once."""

    def __init__(self, batch: int):
        self.batch = batch
        self._rows: list[dict | None] = [None] * batch
        self._spaces: list[pymunk.Space | None] = [None] * batch
        self._packed: tuple | None = None

    def load(self, row: int, space: pymunk.Space) -> None:
        """Take row ``row``'s static shapes from ``space`` (again only when the space is a new one)."""
        if self._spaces[row] is space:
            return
        circles, segments, polys = [], [], []
        for sh in space.static_body.shapes:
            if isinstance(sh, pymunk.Circle):
                circles.append((sh.offset.x, sh.offset.y, sh.radius))
            elif isinstance(sh, pymunk.Segment):
                segments.append((sh.a.x, sh.a.y, sh.b.x, sh.b.y, sh.normal.x, sh.normal.y, sh.radius))
            elif isinstance(sh, pymunk.Poly):
                polys.append(([(v.x, v.y) for v in sh.get_vertices()], sh.radius))
            else:
                raise TypeError(f"StaticRays: cannot cast rays against {type(sh).__name__}")
        self._rows[row] = {"circles": circles, "segments": segments, "polys": polys}
        self._spaces[row] = space
        self._packed = None

    def _pack(self) -> tuple:
        """Every row's shapes as padded (B, K, …) arrays with their counts per row."""
        B = self.batch
        rows = [r or {"circles": [], "segments": [], "polys": []} for r in self._rows]
        nc = np.array([len(r["circles"]) for r in rows], np.int64)
        ns = np.array([len(r["segments"]) for r in rows], np.int64)
        npoly = np.array([len(r["polys"]) for r in rows], np.int64)
        nv = max((len(v) for r in rows for v, _ in r["polys"]), default=1)
        circ = np.zeros((B, max(nc.max(), 1), 3))
        seg = np.zeros((B, max(ns.max(), 1), 7))
        pv = np.zeros((B, max(npoly.max(), 1), nv, 2))
        pn = np.zeros_like(pv)
        pcount = np.zeros(pv.shape[:2], np.int64)
        prad = np.zeros(pv.shape[:2])
        for b, r in enumerate(rows):
            for k, c in enumerate(r["circles"]):
                circ[b, k] = c
            for k, s in enumerate(r["segments"]):
                seg[b, k] = s
            for k, (verts, rad) in enumerate(r["polys"]):
                for i, (x, y) in enumerate(verts):
                    px, py = verts[i - 1]
                    ex, ey = y - py, -(x - px)  # n = normalize(rperp(v_i − v_{i−1})), as Chipmunk's SetVerts
                    scale = 1.0 / (math.sqrt(ex * ex + ey * ey) + _TINY)
                    pv[b, k, i], pn[b, k, i] = (x, y), (ex * scale, ey * scale)
                pcount[b, k], prad[b, k] = len(verts), rad
        return circ, nc, seg, ns, pv, pn, pcount, prad, npoly

    def cast(self, rows: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """α of the first static shape along each segment from ``a[i]`` (n, 2) to ``b[i, j]`` (n, N, 2) in
        row ``rows[i]``'s space: (n, N), 1.0 on a miss (``Space.segment_query_first`` with radius 0)."""
        if self._packed is None:
            self._packed = self._pack()
        out = np.empty(b.shape[:2])
        _cast(np.asarray(rows, np.int64), np.ascontiguousarray(a, np.float64), np.ascontiguousarray(b, np.float64),
              *self._packed, out)
        return out
