"""landmark_changes (animat/worlds/arena/landmark_changes.py): each change alters what it says and nothing else."""

import numpy as np
import pytest
from pydantic import ValidationError

from animat.checks import example_world

LAYOUT = {"random": {"count": 4, "size": [0.2, 0.4], "clearance": 0.45},
          "landmarks": {"count": 12, "clearance": 0.3, "spacing": 1.0}, "seed": 3, "per": "run"}
BASE = {"type": "arena", "size": [10.0, 10.0], "layout": LAYOUT,
        "landmarks": [{"id": 0, "at": [1.0, 1.0]}, {"id": 1, "at": [9.0, 9.0]}]}


def placed(changes=(), runs=(0, 1)):
    w = example_world({**BASE, "landmark_changes": list(changes)}, np.asarray(runs), 11)
    return w.landmark_ids, np.array(w.view().landmarks)


def test_moving_one_landmark_by_name_moves_it_that_far_and_nothing_else():
    ids, before = placed()
    _, after = placed([{"ids": [5], "move": 2.0}])
    k = int(np.flatnonzero(ids == 5)[0])
    others = np.arange(len(ids)) != k
    np.testing.assert_array_equal(after[:, others], before[:, others])
    np.testing.assert_allclose(np.hypot(*(after[:, k] - before[:, k]).T), [2.0, 2.0], rtol=1e-12)
    assert not np.array_equal(after[0, k], after[1, k] - before[1, k] + before[0, k])  # each run its own direction


def test_removal_swap_and_a_cluster():
    ids, before = placed()
    _, gone = placed([{"ids": [0, 7], "remove": True}])
    assert np.isnan(gone[:, ids == 0]).all()
    assert np.isnan(gone[:, ids == 7]).all() and np.isfinite(gone[:, ~np.isin(ids, [0, 7])]).all()
    _, swapped = placed([{"ids": [1, 4], "swap": True}])
    np.testing.assert_array_equal(swapped[:, ids == 1], before[:, ids == 4])
    np.testing.assert_array_equal(swapped[:, ids == 4], before[:, ids == 1])
    _, cluster = placed([{"random": 3, "near": [1.0, 1.0], "remove": True}])
    for b in range(2):  # the three nearest (0,0)-corner landmarks of each run's own layout
        d = np.hypot(before[b, :, 0] - 1.0, before[b, :, 1] - 1.0)
        np.testing.assert_array_equal(np.isnan(cluster[b, :, 0]), np.isin(np.arange(len(ids)), np.argsort(d)[:3]))


def test_random_picks_come_from_their_own_stream_and_are_reproducible():
    _, a = placed([{"random": 4, "move": 1.5}])
    _, b = placed([{"random": 4, "move": 1.5}])
    np.testing.assert_array_equal(a, b)
    ids, before = placed()
    moved = ~np.isclose(a, before).all(axis=2)
    assert (moved.sum(axis=1) == 4).all()
    np.testing.assert_allclose(np.hypot(*(a - before)[moved].T), 1.5, rtol=1e-12)


@pytest.mark.parametrize("change, message", [
    ({"ids": [99], "move": 1.0}, "landmark_changes[0]: no landmark has id 99 (the ids are 0–13)"),
    ({"ids": [2], "move": 1.0, "remove": True}, "give exactly one of move, remove and swap (got ['move', 'remove'])"),
    ({"move": 1.0}, "give exactly one of ids (which landmarks) and random (how many, drawn)"),
    ({"ids": [2], "swap": True}, "landmark_changes[0]: swap needs at least two landmarks"),
])
def test_bad_changes_are_refused_with_what_was_expected(change, message):
    with pytest.raises(ValidationError) as exc:
        placed([change])
    assert message in str(exc.value)
