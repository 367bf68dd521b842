"""CMAC tile coordinates and indices against values worked out by hand.

The rules are the thesis's eq. 4.1.2 and Sutton's tiles3 displacement (docs/literature.md ch. 4)."""

import textwrap
from typing import ClassVar

import numpy as np
import pytest

from animat.behaviours.coders.cmac import CMAC
from animat.checks import check_module, standalone, step_context


def cmac(B=1, n=2, **params):
    return standalone(CMAC, params, {"x": (n,)}, batch=B, name="code")


def ctx(B=1, active=None):
    return step_context(B, active=active)


def code(mod, points, active=None):
    points = np.asarray(points, dtype=float)
    mod.step({"x": points}, ctx(len(points), active))
    return {k: v.copy() for k, v in mod.out.items()}


# The 2-D example: T = 4 tilings of 4×4 tiles over [0, 1]² (the thesis's fig. 4.3), x = (0.42, 0.13).
# q = floor(x · T · tiles) = floor((6.72, 2.08)) = (6, 2); c_{t,d} = (q_d + o_{t,d}) // 4.
# One-to-one: S = 5·5 = 25 tiles per tiling, strides (5, 1), index = 25 t + 5 c_0 + c_1, size 100.
FIG_4_3 = {"tilings": 4, "tiles": 4, "low": 0.0, "high": 1.0}
X = [[0.42, 0.13]]


def test_uniform_displacement_by_hand():
    # o_{t,d} = t:  t0 (6//4, 2//4) = (1, 0)   t1 (7//4, 3//4) = (1, 0)
    #               t2 (8//4, 4//4) = (2, 1)   t3 (9//4, 5//4) = (2, 1)
    # indices: 0 + 5 + 0 = 5;  25 + 5 = 30;  50 + 10 + 1 = 61;  75 + 10 + 1 = 86
    out = code(cmac(**FIG_4_3, displacement="uniform"), X)
    np.testing.assert_array_equal(out["coords"][0], [[1, 0], [1, 0], [2, 1], [2, 1]])
    np.testing.assert_array_equal(out["active"][0], [5, 30, 61, 86])
    assert out["out"].shape == (1, 100)
    np.testing.assert_array_equal(np.flatnonzero(out["out"][0]), [5, 30, 61, 86])
    np.testing.assert_array_equal(out["out"][0, [5, 30, 61, 86]], 0.25)


def test_asymmetric_displacement_by_hand():
    # o_{t,0} = t mod 4 = 0, 1, 2, 3;  o_{t,1} = 3t mod 4 = 0, 3, 2, 1
    # t0 (6//4, 2//4) = (1, 0)   t1 (7//4, 5//4) = (1, 1)   t2 (8//4, 4//4) = (2, 1)   t3 (9//4, 3//4) = (2, 0)
    # indices: 5;  25 + 5 + 1 = 31;  50 + 10 + 1 = 61;  75 + 10 + 0 = 85
    out = code(cmac(**FIG_4_3), X)  # asymmetric is the default
    np.testing.assert_array_equal(out["coords"][0], [[1, 0], [1, 1], [2, 1], [2, 0]])
    np.testing.assert_array_equal(out["active"][0], [5, 31, 61, 85])
    np.testing.assert_array_equal(out["out"][0, [5, 31, 61, 85]], 0.25)
    assert out["out"].sum() == 1.0


def test_range_ends_and_clipping():
    # x = high gives q = 16 → c = (16 + o) // 4 = 4 in every tiling (the overhanging last tile);
    # x below low is clipped to low: q = 0 → c = o // 4 = 0.  Indices 25 t + 5·4 + 0 = 20, 45, 70, 95
    out = code(cmac(**FIG_4_3), [[1.0, -3.0]])
    np.testing.assert_array_equal(out["coords"][0], [[4, 0]] * 4)
    np.testing.assert_array_equal(out["active"][0], [20, 45, 70, 95])


def test_per_dimension_tiles_and_ranges():
    # T = 2, tiles (2, 3), low (−1, 0), high (1, 3): x = (0.1, 2.9)
    # q = floor(((1.1)·2·2/2, 2.9·2·3/3)) = floor((2.2, 5.8)) = (2, 5); o_t = (t, 3t mod 2) = (0, 0), (1, 1)
    # t0 (2//2, 5//2) = (1, 2); t1 (3//2, 6//2) = (1, 3); S = 3·4 = 12, strides (4, 1)
    # indices 4 + 2 = 6; 12 + 4 + 3 = 19
    out = code(cmac(tilings=2, tiles=[2, 3], low=[-1.0, 0.0], high=[1.0, 3.0]), [[0.1, 2.9]])
    np.testing.assert_array_equal(out["coords"][0], [[1, 2], [1, 3]])
    np.testing.assert_array_equal(out["active"][0], [6, 19])
    assert out["out"].shape == (1, 24)


def test_code_sums_to_one_everywhere():
    pts = np.random.default_rng(0).uniform(-0.5, 1.5, size=(50, 2))
    for params in (FIG_4_3, {**FIG_4_3, "displacement": "uniform"}, {**FIG_4_3, "hash_size": 7}):
        out = code(cmac(B=50, **params), pts)
        np.testing.assert_allclose(out["out"].sum(axis=1), 1.0)
        assert ((out["out"] == 0) | (out["out"] >= 0.25)).all()


def _hash_by_hand(t, coords, size):
    mask = (1 << 64) - 1

    def mix(z):
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        return z ^ (z >> 31)

    h = t
    for c in coords:
        h = mix((h * 0x9E3779B97F4A7C15 + c + 1) & mask)
    return h % size


def test_hashing_follows_the_documented_formula_stays_in_range_and_is_deterministic():
    pts = np.random.default_rng(2).uniform(0, 1, size=(200, 2))
    a = code(cmac(B=200, **FIG_4_3, hash_size=13), pts)
    b = code(cmac(B=200, **FIG_4_3, hash_size=13), pts)
    np.testing.assert_array_equal(a["active"], b["active"])
    assert a["active"].min() >= 0 and a["active"].max() < 13
    assert a["out"].shape == (200, 13)
    plain = code(cmac(B=200, **FIG_4_3), pts)
    np.testing.assert_array_equal(a["coords"], plain["coords"])  # hashing changes indices, not tiles
    for row in (0, 17, 199):
        want = [_hash_by_hand(t, a["coords"][row, t].tolist(), 13) for t in range(4)]
        np.testing.assert_array_equal(a["active"][row], want)
        expect = np.zeros(13)
        np.add.at(expect, want, 0.25)  # collisions add
        np.testing.assert_array_equal(a["out"][row], expect)


def test_raw_mode_gives_coordinates_only():
    out = code(cmac(**FIG_4_3, raw=True), X)
    np.testing.assert_array_equal(out["coords"][0], [[1, 0], [1, 1], [2, 1], [2, 0]])
    assert not out["out"].any() and not out["active"].any()


def test_moving_input_clears_old_tiles_and_inactive_rows_keep_theirs():
    mod = cmac(B=2, **FIG_4_3)
    code(mod, [[0.1, 0.1], [0.1, 0.1]])
    out = code(mod, [[0.9, 0.9], [0.9, 0.9]], active=np.array([True, False]))
    assert out["out"][0].sum() == 1.0 and np.count_nonzero(out["out"][0]) == 4
    np.testing.assert_array_equal(out["out"][1], code(cmac(**FIG_4_3), [[0.1, 0.1]])["out"][0])


def test_batched_equals_alone():
    pts = np.random.default_rng(1).uniform(-0.2, 1.2, size=(10, 2))
    params = {**FIG_4_3, "hash_size": 11}
    batched = code(cmac(B=10, **params), pts)
    for i in range(10):
        alone = code(cmac(**params), pts[i:i + 1])
        for k in alone:
            np.testing.assert_array_equal(alone[k][0], batched[k][i])


class HashedCMAC(CMAC):
    example: ClassVar = {"params": {"tilings": 8, "tiles": 3, "low": -2.0, "high": 2.0, "hash_size": 5,
                                    "displacement": "uniform"}, "inputs": {"x": (3,)}}


def test_conforms():
    check_module(CMAC)
    check_module(HashedCMAC)


def test_params_are_checked():
    with pytest.raises(ValueError, match="expected finite low < high"):
        CMAC.Params.model_validate({"tilings": 4, "tiles": 4, "low": 1.0, "high": 0.0})
    with pytest.raises(ValueError, match="different numbers of dimensions"):
        CMAC.Params.model_validate({"tilings": 4, "tiles": [4, 4], "low": [0.0], "high": 1.0})


def test_wrong_number_of_ranges_is_a_located_error():
    from animat.dsl import ScenarioError, load_scenario_text

    text = textwrap.dedent("""\
        name: t
        world: {type: random_walk, states: 4}
        agent:
          modules:
            code: {type: cmac, inputs: {x: world.ideal}, tilings: 8, tiles: 4, low: [0, 0, 0], high: 1}
        """)
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text)
    assert str(info.value) == "<string>:5:11: agent.modules.code: low: 3 values for 4 inputs"


def test_a_huge_one_to_one_table_asks_for_hashing():
    from animat.dsl import ScenarioError, load_scenario_text

    text = textwrap.dedent("""\
        name: t
        world: {type: random_walk, states: 8}
        agent:
          modules:
            code: {type: cmac, inputs: {x: world.ideal}, tilings: 8, tiles: 10, low: 0, high: 1}  # 8·11^8
        """)
    with pytest.raises(ScenarioError, match="the one-to-one table would have 1714871048 entries"):
        load_scenario_text(text)


def test_a_nan_input_stays_in_its_own_row():
    import warnings

    mod = cmac(B=2, **FIG_4_3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the NaN → int cast
        out = code(mod, [[np.nan, 0.5], [0.42, 0.13]])
    assert out["active"].min() >= 0 and out["active"][0].max() < 100
    np.testing.assert_array_equal(out["active"][1], [5, 31, 61, 85])
    np.testing.assert_array_equal(out["out"].sum(axis=1), [1.0, 1.0])
