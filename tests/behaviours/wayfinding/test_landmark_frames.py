"""landmark_frames (thesis ch. 8): β-coding against hand-computed coordinates, exact recall from any
viewpoint without noise, collinear frames refused, chaining over three links, and growing memory
that checkpoints and stays the same batched or alone."""

import math

import numpy as np
import pytest

from animat.behaviours.wayfinding.landmark_frames import beta_of, frame_shape  # noqa: E402
from animat.checks import check_module, standalone, step_context
from animat.errors import CapacityError
from animat.registry import MODULES

FRAMES = MODULES["landmark_frames"]
SLOTS = 12
# an arena with 12 landmark identities and one goal place: the module sizes its capacity from it
WORLD = {"type": "arena", "size": [30.0, 10.0],
         "landmarks": [{"id": i, "at": [1.0 + 2 * i, 2.0]} for i in range(12)],
         "goals": [{"at": [1.0, 1.0], "radius": 0.3, "ends": False}]}


def frames(batch: int = 1, **params):
    return standalone(FRAMES, {"places": 1, **params}, {"ids": (SLOTS,), "xy": (SLOTS, 2)}, batch=batch,
                      world=WORLD)


def view(points: dict[int, tuple[float, float]], pose: tuple[float, float, float]):
    """ids (1, SLOTS) and egocentric [ahead, left] positions (1, SLOTS, 2) of world ``points`` seen from ``pose``."""
    x, y, h = pose
    c, s = math.cos(h), math.sin(h)
    ids = np.full((1, SLOTS), -1, np.int64)
    xy = np.zeros((1, SLOTS, 2))
    for k, (i, (px, py)) in enumerate(points.items()):
        dx, dy = px - x, py - y
        ids[0, k], xy[0, k] = i, (c * dx + s * dy, -s * dx + c * dy)
    return ids, xy


def tick(mod, points, pose, place=-1, learn=True):
    ids, xy = view(points, pose)
    return mod.step({"ids": ids, "xy": xy, "place": np.array([place])}, step_context(learn=learn))


def truth(goal, pose):
    (gx, gy), (x, y, h) = goal, pose
    c, s = math.cos(h), math.sin(h)
    return np.array([c * (gx - x) + s * (gy - y), -s * (gx - x) + c * (gy - y)])


def test_beta_is_the_barycentric_coordinates_worked_by_hand():
    # A = (0, 0), B = (4, 0), C = (0, 4), T = (1, 1): T = 0.5 A + 0.25 B + 0.25 C
    P = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]])
    assert beta_of(P, np.array([1.0, 1.0])) == pytest.approx([0.5, 0.25, 0.25], abs=1e-15)
    # the same four points seen from a viewpoint turned and moved: the same β (viewpoint-invariant)
    mod = frames()
    world = {0: (0.0, 0.0), 1: (4.0, 0.0), 2: (0.0, 4.0), 3: (1.0, 1.0)}
    tick(mod, world, (7.0, -3.0, 2.1))
    alive = mod.unit_alive[0]
    mine = alive & (mod.unit_target[0] == 3)
    assert mine.sum() == 1  # four in view: one β-unit for T in the frame of the other three
    order = np.argsort(mod.lm_id[0][mod.unit_frame[0][mine][0]])  # A, B, C by identity
    assert mod.unit_beta[0][mine][0][order] == pytest.approx([0.5, 0.25, 0.25], abs=1e-12)
    # A = 2T − ½B − ½C (‖β‖ 2.1) is stored too; B = 4T − 2A − C and C likewise (‖β‖ 4.6) are refused:
    # they would amplify the frame's errors more than max_beta (3) times
    assert sorted(mod.lm_id[0][mod.unit_target[0][alive]].tolist()) == [0, 3]
    wide = frames(max_beta=5.0)
    tick(wide, world, (7.0, -3.0, 2.1))
    assert wide.unit_alive.sum() == 4  # every one of the four, in the frame of the other three


def test_frame_shape_is_twice_the_area_over_the_longest_side_squared():
    equilateral = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, math.sqrt(3) / 2]])
    assert frame_shape(equilateral) == pytest.approx(math.sqrt(3) / 2)
    assert frame_shape(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])) == 0.0


GOAL = (5.0, 5.0)
SITE = {0: (3.0, 4.0), 1: (7.0, 3.5), 2: (5.5, 8.0)}


def test_a_goal_place_is_recalled_exactly_from_any_viewpoint_without_noise():
    mod = frames()
    tick(mod, SITE, (*GOAL, 0.3), place=0)  # standing on the goal: its β-unit in the frame 0, 1, 2
    rng = np.random.default_rng(0)
    for _ in range(50):
        pose = (float(rng.uniform(-20, 20)), float(rng.uniform(-20, 20)), float(rng.uniform(-math.pi, math.pi)))
        out = tick(mod, SITE, pose, learn=False)
        assert out["located"][0] and out["chain"][0] == 1
        assert np.abs(out["goal"][0] - truth(GOAL, pose)).max() < 1e-9
        assert out["distance"][0] == pytest.approx(np.hypot(*truth(GOAL, pose)), abs=1e-9)


def test_collinear_frames_are_refused():
    mod = frames()
    line = {0: (1.0, 1.0), 1: (3.0, 1.0 + 1e-4), 2: (5.0, 1.0)}  # shape 2e-4/16 ≪ min_shape 0.1
    out = tick(mod, line, (*GOAL, 0.0), place=0)
    assert not mod.unit_alive.any()
    assert not out["located"][0] and out["chain"][0] == -1 and out["confidence"][0] == 0.0
    # and with four in view, a landmark is never coded in a collinear frame of the other three
    mod = frames()
    tick(mod, {**line, 3: (3.0, 4.0)}, (3.0, -2.0, 1.0))
    targets = mod.unit_target[0][mod.unit_alive[0]]
    assert sorted(targets.tolist()) == [0, 1, 2]  # 3's only frame, 0-1-2, is refused


ZIGZAG = {i: (2.0 * i, 0.0 if i % 2 == 0 else 2.0) for i in range(7)}


def test_chaining_over_three_links_locates_a_goal_whose_frame_is_out_of_sight():
    mod = frames(per_target=3)
    goal = (1.5, 0.8)
    tick(mod, {i: ZIGZAG[i] for i in (0, 1, 2)}, (*goal, 0.0), place=0)  # the goal in the frame 0, 1, 2
    for i in range(4):  # a tour of sliding windows of four: landmark i+k in the frame of the other three
        tick(mod, {j: ZIGZAG[j] for j in range(i, i + 4)}, (2.0 * i + 3.0, -3.0, 1.5))
    pose = (9.0, -6.0, 2.0)
    out = tick(mod, {j: ZIGZAG[j] for j in (2, 3, 4)}, pose, learn=False)
    # 1 from {2, 3, 4}, then 0 from {1, 2, 3}, then the goal from {0, 1, 2}: three β-units in series
    assert out["located"][0] and out["chain"][0] == 3
    assert np.abs(out["goal"][0] - truth(goal, pose)).max() < 1e-9
    far = tick(mod, {j: ZIGZAG[j] for j in (4, 5, 6)}, pose, learn=False)
    # 3 had its three β-units (per_target) from windows 0–2, so window 3 coded it in no frame inside
    # {4, 5, 6}: the chain cannot start from there
    assert not far["located"][0]


@pytest.mark.parametrize("max_chain, located", [(3, True), (2, False)])
def test_best_first_spreading_finds_the_same_exact_chain_within_max_chain(max_chain, located):
    mod = frames(per_target=3, spread="best_first", max_chain=max_chain)
    goal = (1.5, 0.8)
    tick(mod, {i: ZIGZAG[i] for i in (0, 1, 2)}, (*goal, 0.0), place=0)
    for i in range(4):
        tick(mod, {j: ZIGZAG[j] for j in range(i, i + 4)}, (2.0 * i + 3.0, -3.0, 1.5))
    pose = (9.0, -6.0, 2.0)
    out = tick(mod, {j: ZIGZAG[j] for j in (2, 3, 4)}, pose, learn=False)
    assert bool(out["located"][0]) is located  # the only chain to the goal has three links
    if located:
        assert out["chain"][0] == 3 and np.abs(out["goal"][0] - truth(goal, pose)).max() < 1e-9


def test_self_consistency_drops_a_moved_landmark_and_still_locates_the_goal_exactly():
    rng = np.random.default_rng(3)
    pts = {i: (float(rng.uniform(0, 10)), float(rng.uniform(0, 10))) for i in range(8)}
    goal = (5.0, 5.0)
    plain, checked = frames(error_scale=0.05), frames(suspect=3.0, error_scale=0.05)
    for _ in range(30):  # a noise-free tour from viewpoints that see every landmark
        pose = (float(rng.uniform(0, 10)), float(rng.uniform(0, 10)), 0.0)
        for mod in (plain, checked):
            tick(mod, pts, pose)
    for mod in (plain, checked):  # the goal coded in the frame of landmarks 1, 2, 3 only
        tick(mod, {i: pts[i] for i in (1, 2, 3)}, (*goal, 0.0), place=0)
    pose = (1.0, 9.0, 0.3)
    same = [float(tick(mod, pts, pose, learn=False)["confidence"][0]) for mod in (plain, checked)]
    assert same[0] > 0.0 and same[1] == same[0]  # nothing moved: every checked unit agrees
    moved = {**pts, 2: (pts[2][0] + 2.0, pts[2][1])}  # landmark 2 stands 2 m from where it was learned
    out = [tick(mod, moved, pose, learn=False) for mod in (plain, checked)]
    error = [float(np.hypot(*(o["goal"][0] - truth(goal, pose)))) for o in out]
    assert out[0]["located"][0] and out[1]["located"][0]
    # checked: 2 is left out of the chain's start, reached through the others (where it was learned), and
    # the goal from it; plain: the goal straight from the frame {1, 2, 3} as seen, 2 m off in one landmark
    assert error[1] < 1e-9 < 0.1 < error[0] and out[1]["chain"][0] == 2 and out[0]["chain"][0] == 1
    assert out[1]["confidence"][0] < same[1]  # fewer checked units agree


def test_noise_costs_accuracy_and_the_choice_rules_differ():
    rng = np.random.default_rng(1)
    pts = {i: (float(rng.uniform(0, 12)), float(rng.uniform(0, 12))) for i in range(8)}
    goal = (6.0, 6.0)

    def noisy(points, pose, sd):
        out = {}
        x, y, _ = pose
        for i, (px, py) in points.items():
            d = math.hypot(px - x, py - y) * (1 + sd * rng.normal())
            a = math.atan2(py - y, px - x)
            out[i] = (x + d * math.cos(a), y + d * math.sin(a))
        return out

    errs = {}
    for choose in ("smallest_beta", "weighted"):
        mod = frames(choose=choose)
        for _ in range(40):
            pose = (float(rng.uniform(0, 12)), float(rng.uniform(0, 12)), 0.0)
            tick(mod, noisy(pts, pose, 0.02), pose)
        for _ in range(3):
            tick(mod, noisy(pts, (*goal, 0.0), 0.02), (*goal, 0.0), place=0)
        e = []
        for _ in range(30):
            pose = (float(rng.uniform(0, 12)), float(rng.uniform(0, 12)), 0.0)
            seen = {i: pts[i] for i in list(pts)[:5]}
            out = tick(mod, noisy(seen, pose, 0.02), pose, learn=False)
            assert out["located"][0] and 0.0 < out["confidence"][0] < 1.0
            e.append(float(np.hypot(*(out["goal"][0] - truth(goal, pose)))))
        errs[choose] = np.mean(e)
    assert 1e-3 < errs["smallest_beta"] < 2.0 and 1e-3 < errs["weighted"] < 2.0
    assert errs["smallest_beta"] != errs["weighted"]


def test_memory_grows_with_landmarks_and_is_fixed_capacity():
    mod = frames(per_target=2)
    assert mod.unit_alive.shape == (1, 2 * (12 + 1))  # per_target × (landmark units + places)
    for i in range(5):
        out = tick(mod, {j: ZIGZAG[j] for j in range(i, i + 2 + 1)}, (2.0 * i, -3.0, 0.0))
    assert out["landmark_units"][0] == 7 and out["units"][0] == 0  # three in view: no β-unit yet
    tick(mod, {j: ZIGZAG[j] for j in range(4)}, (3.0, -3.0, 0.0))
    assert mod.unit_alive.sum() == 4


def test_a_capacity_too_small_is_a_clear_error():
    mod = frames(landmarks=3)
    with pytest.raises(CapacityError) as exc:
        tick(mod, {j: ZIGZAG[j] for j in range(4)}, (3.0, -3.0, 0.0))
    assert str(exc.value) == ("landmark_frames 'm': landmarks: 3 is too small: run 0 saw a 4th landmark identity (3) "
                              "in its 1st trial; set agent.modules.m.landmarks to 12 or more (one unit per identity "
                              "the arena's landmarks show: leave landmarks out for that)")


def test_conformance_batched_equals_alone_and_state_round_trip():
    check_module(FRAMES)


def test_growing_memory_resumes_exactly_and_rows_are_independent():
    rng = np.random.default_rng(2)
    pts = {i: (float(rng.uniform(0, 12)), float(rng.uniform(0, 12))) for i in range(10)}
    seq = []
    for t in range(30):
        pose = (float(rng.uniform(0, 12)), float(rng.uniform(0, 12)), float(rng.uniform(-3, 3)))
        seen = {i: p for i, p in pts.items() if math.dist(p, pose[:2]) < 7.0}
        ids, xy = view(seen, pose)
        seq.append((ids, xy + 0.01 * rng.normal(size=xy.shape), np.array([0 if t % 7 == 0 else -1])))

    def play(mod, steps, rows=2):
        outs = []
        for ids, xy, place in steps:
            x = {"ids": np.repeat(ids, rows, 0), "xy": np.repeat(xy, rows, 0), "place": np.repeat(place, rows)}
            outs.append({k: v.copy() for k, v in mod.step(x, step_context(rows, learn=True)).items()})
        return outs

    whole = play(frames(batch=2, choose="random"), seq)
    first = frames(batch=2, choose="random")
    play(first, seq[:15])
    saved, rng_saved = first.state_dict(), first.rng.state_dict()
    resumed = frames(batch=2, choose="random")
    resumed.load_state_dict(saved)
    resumed.rng.load_state_dict(rng_saved)
    rest = play(resumed, seq[15:])
    for a, b in zip(whole[15:], rest):
        for k in a:
            assert np.array_equal(a[k], b[k], equal_nan=True), k
    alone = play(frames(batch=1, choose="random"), seq, rows=1)
    for a, b in zip(whole, alone):
        for k in a:
            assert np.array_equal(a[k][:1], b[k], equal_nan=True), k
    assert whole[-1]["units"][0] > whole[5]["units"][0] > 0  # the memory grew during the sequence
