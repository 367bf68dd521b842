"""The way-finding arbiter: which model drives, and what it proposes, by the documented rules."""

import numpy as np
import pytest

from animat.checks import check_module, standalone, step_context
from animat.registry import MODULES

SHAPES = {"goal_1": (2,), "located_1": (), "confidence_1": (), "goal_2": (2,), "located_2": (),
          "confidence_2": (), "goal_3": (2,)}


def proposals():
    # row 0: both located, model 2 more confident; row 1: model 1 alone located; row 2: none but model 3,
    # which has no located/confidence inputs (always located, confidence 1); row 3: a tie goes to model 1
    g1 = np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [4.0, 0.0]])
    g2 = np.array([[0.0, 1.0], [0.0, 2.0], [0.0, 3.0], [0.0, 4.0]])
    g3 = np.array([[5.0, 5.0]] * 4)
    return {"goal_1": g1, "located_1": np.array([True, True, False, True]),
            "confidence_1": np.array([0.2, 0.5, 0.9, 0.4]),
            "goal_2": g2, "located_2": np.array([True, False, False, True]),
            "confidence_2": np.array([0.6, 0.9, 0.9, 0.4]), "goal_3": g3}


def test_the_most_confident_located_model_drives():
    arb = standalone(MODULES["wayfinding_arbiter"], {"rule": "max"}, SHAPES, batch=4)
    arb.step(proposals(), step_context(4))
    np.testing.assert_array_equal(arb.out["winner"], [3, 3, 3, 3])  # model 3: always located, confidence 1
    arb2 = standalone(MODULES["wayfinding_arbiter"], {"rule": "max"},
                      {k: v for k, v in SHAPES.items() if k != "goal_3"}, batch=4)
    x = {k: v for k, v in proposals().items() if k != "goal_3"}
    arb2.step(x, step_context(4))
    np.testing.assert_array_equal(arb2.out["winner"], [2, 1, 0, 1])
    np.testing.assert_allclose(arb2.out["goal"], [[0.0, 1.0], [2.0, 0.0], [0.0, 0.0], [4.0, 0.0]])
    np.testing.assert_array_equal(arb2.out["located"], [True, True, False, True])
    np.testing.assert_allclose(arb2.out["confidence"], [0.6, 0.5, 0.0, 0.4])
    np.testing.assert_allclose(arb2.out["bearing"], [np.pi / 2, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(arb2.out["distance"], [1.0, 2.0, 0.0, 4.0])


def test_weighted_is_the_confidence_weighted_mean_of_located_vectors():
    shapes = {k: v for k, v in SHAPES.items() if k != "goal_3"}
    arb = standalone(MODULES["wayfinding_arbiter"], {"rule": "weighted"}, shapes, batch=4)
    x = {k: v for k, v in proposals().items() if k != "goal_3"}
    arb.step(x, step_context(4))
    # row 0: (0.2·[1, 0] + 0.6·[0, 1]) / 0.8; row 1: model 1 only; row 3: equal weights
    np.testing.assert_allclose(arb.out["goal"], [[0.25, 0.75], [2.0, 0.0], [0.0, 0.0], [2.0, 2.0]])
    np.testing.assert_array_equal(arb.out["winner"], [2, 1, 0, 1])


def test_consensus_outvotes_a_confident_model_the_others_disagree_with():
    shapes = {f"{k}_{i}": (2,) if k == "goal" else () for i in (1, 2, 3) for k in ("goal", "located", "confidence")}
    north, north_east, east, south = [0.0, 3.0], [2.0, 2.5], [3.0, 0.0], [0.0, -0.2]
    # rows: 0 homing (3) confident and alone pointing east; 1 all three agree; 2 homing alone located;
    # 3 all within `near` of the goal, bearings apart; 4 none located
    x = {"goal_1": np.array([north, north, north, [0.2, 0.1], north]),
         "goal_2": np.array([north_east, north_east, north_east, [-0.1, 0.3], north_east]),
         "goal_3": np.array([east, [1.0, 3.0], east, south, east]),
         "located_1": np.array([True, True, False, True, False]),
         "located_2": np.array([True, True, False, True, False]),
         "located_3": np.array([True, True, True, True, False]),
         "confidence_1": np.full(5, 0.6), "confidence_2": np.full(5, 0.5), "confidence_3": np.full(5, 0.9)}
    arb = standalone(MODULES["wayfinding_arbiter"], {"rule": "consensus"}, shapes, batch=5)
    arb.step(x, step_context(5))
    # row 0: frames' support 0.6 + 0.5 (north and north-east agree within 45°) beats homing's 0.9 alone
    np.testing.assert_array_equal(arb.out["winner"], [1, 3, 3, 3, 0])
    np.testing.assert_allclose(arb.out["goal"][0], north)
    np.testing.assert_array_equal(arb.out["located"], [True, True, True, True, False])
    np.testing.assert_allclose(arb.out["confidence"], [0.6, 0.9, 0.9, 0.9, 0.0])
    most = standalone(MODULES["wayfinding_arbiter"], {"rule": "max"}, shapes, batch=5)
    most.step(x, step_context(5))
    np.testing.assert_array_equal(most.out["winner"], [3, 3, 3, 3, 0])  # max follows homing in row 0
    narrow = standalone(MODULES["wayfinding_arbiter"], {"rule": "consensus", "agree_angle": 30.0}, shapes, batch=5)
    narrow.step(x, step_context(5))
    assert narrow.out["winner"][0] == 3  # north and north-east are 38.7° apart: no agreement, max decides


def test_a_threshold_ignores_unsure_models():
    shapes = {k: v for k, v in SHAPES.items() if k != "goal_3"}
    arb = standalone(MODULES["wayfinding_arbiter"], {"threshold": 0.45}, shapes, batch=4)
    arb.step({k: v for k, v in proposals().items() if k != "goal_3"}, step_context(4))
    np.testing.assert_array_equal(arb.out["winner"], [2, 1, 0, 0])


def test_inactive_rows_keep_their_outputs():
    shapes = {k: v for k, v in SHAPES.items() if k != "goal_3"}
    arb = standalone(MODULES["wayfinding_arbiter"], {}, shapes, batch=4)
    x = {k: v for k, v in proposals().items() if k != "goal_3"}
    arb.step(x, step_context(4))
    before = {k: v.copy() for k, v in arb.out.items()}
    x["confidence_1"] = np.array([1.0, 1.0, 1.0, 1.0])
    ctx = step_context(4)
    ctx.active[:] = [False, True, True, False]
    arb.step(x, ctx)
    for k in before:
        np.testing.assert_array_equal(arb.out[k][[0, 3]], before[k][[0, 3]], err_msg=k)


def test_conformance():
    check_module(MODULES["wayfinding_arbiter"])


def test_located_without_goal_is_a_validation_problem():
    arb = MODULES["wayfinding_arbiter"]("a", MODULES["wayfinding_arbiter"].Params())
    assert arb.check_inputs({"goal_1", "located_2"}) == ["located_2: connected without goal_2"]
    with pytest.raises(KeyError):
        MODULES["wayfinding_arbiter"].inputs["goal_5"]
