"""The rule language: both rule forms, 'any', weights, several outputs, and exact located errors."""

import textwrap

import numpy as np
import pytest

from animat.behaviours.fuzzy import RuleError, evaluate, load_rules, load_rules_text

HEAD = textwrap.dedent("""\
    inputs:
      angle:
        range: [-1, 1]
        terms:
          neg: {mean: -0.5, width: 0.3}
          pos: {mean: 0.5, width: 0.4}
      velocity:
        range: [-2, 2]
        terms:
          neg: {mean: -1, width: 0.5}
          pos: {mean: 1, width: 0.7}
    outputs:
      force: {range: [-10, 10], terms: {left: -10, right: 10}}
      value: {}
    rules:
    """)


def problems(text: str) -> list[str]:
    with pytest.raises(RuleError) as info:
        load_rules_text(text, "r.yaml")
    return [str(p) for p in info.value.problems]


def test_structured_and_text_rules_read_alike():
    a = load_rules_text(HEAD + "  - {if: {angle: pos, velocity: neg}, then: {force: right, value: 0.5}, weight: 0.5}\n"
                        "  - {if: {angle: neg}, then: {force: -3, value: 1}}\n")
    b = load_rules_text(HEAD + "  - if angle is pos and velocity is neg then force is right and value is 0.5 "
                        "with weight 0.5\n  - IF angle IS neg THEN force IS -3 AND value IS 1\n")
    assert a.rules == b.rules
    assert a.rules[0].consequents == {"force": 10.0, "value": 0.5}
    assert a.rules[1].conditions == {"angle": "neg"}  # velocity left out: 'any'
    assert a.text(a.rules[0]) == "if angle is pos and velocity is neg then force is 10 and value is 0.5 with weight 0.5"


def test_a_left_out_input_is_the_wide_any_term_and_the_dump_reads_back():
    rb = load_rules_text(HEAD + "  - {if: {angle: pos}, then: {force: 1, value: 0}}\n"
                         "  - {if: {angle: neg, velocity: any}, then: {force: -1, value: 0}}\n")
    any_v = rb.term_of(rb.rules[0], 1)
    assert (any_v.name, any_v.mean, any_v.width) == ("any", 0.0, 40.0)  # 10 × the range [-2, 2]
    assert rb.term_of(rb.rules[1], 1) == any_v
    again = load_rules_text(rb.dump())
    assert again.inputs == rb.inputs and again.outputs == rb.outputs
    assert again.rules[0] == rb.rules[0]


def test_the_evaluator_by_hand():
    rb = load_rules_text(HEAD + "  - {if: {angle: pos, velocity: pos}, then: {force: 10, value: 1}}\n"
                         "  - {if: {angle: neg, velocity: pos}, then: {force: -10, value: 0}, weight: 0.25}\n")
    x = np.array([[0.1, 0.3]])
    a1 = np.exp(-0.5 * ((0.1 - 0.5) / 0.4) ** 2 - 0.5 * ((0.3 - 1) / 0.7) ** 2)
    a2 = 0.25 * np.exp(-0.5 * ((0.1 + 0.5) / 0.3) ** 2 - 0.5 * ((0.3 - 1) / 0.7) ** 2)
    assert evaluate(rb, x, "force")[0] == pytest.approx((10 * a1 - 10 * a2) / (a1 + a2), rel=1e-14)
    np.testing.assert_allclose(evaluate(rb, x), [[(10 * a1 - 10 * a2) / (a1 + a2), a1 / (a1 + a2)]], rtol=1e-14)


def test_unknown_term_in_a_structured_rule():
    assert problems(HEAD + "  - {if: {angle: pso}, then: {force: 1, value: 0}}\n") == [
        "r.yaml:16:18: rules[0].if.angle: unknown term 'pso' of input 'angle'; did you mean 'pos'? "
        "(terms: neg, pos, any)"]


def test_unknown_input_points_at_the_key():
    assert problems(HEAD + "  - {if: {angel: pos}, then: {force: 1, value: 0}}\n") == [
        "r.yaml:16:11: rules[0].if.angel: unknown input 'angel'; did you mean 'angle'? (inputs: angle, velocity)"]


def test_unknown_term_in_a_text_rule_points_at_the_word():
    text = HEAD + '  - "if angle is pos and velocity is slow then force is 1 and value is 0"\n'
    assert problems(text) == [
        "r.yaml:16:38: rules[0]: unknown term 'slow' of input 'velocity' (terms: neg, pos, any)"]


def test_not_and_or_are_refused():
    assert problems(HEAD + "  - if angle is not pos then force is 1 and value is 0\n") == [
        "r.yaml:16:17: rules[0]: 'not' is not supported: a rule is a conjunction of terms "
        "(give the complement a term of its own)"]
    assert problems(HEAD + "  - if angle is pos or velocity is pos then force is 1 and value is 0\n") == [
        "r.yaml:16:21: rules[0]: 'or' is not supported: a rule joins its conditions with 'and' "
        "(write one rule per alternative)"]


def test_every_rule_gives_every_output_and_a_positive_weight():
    assert problems(HEAD + "  - {if: {angle: pos}, then: {force: 1}, weight: 0}\n") == [
        "r.yaml:16:30: rules[0].then: missing output 'value' (every rule gives a value to every output)",
        "r.yaml:16:50: rules[0].weight: expected a weight > 0, got 0"]


def test_unknown_output_value_and_output_name():
    assert problems(HEAD + "  - if angle is pos then force is rihgt and valeu is 0\n") == [
        "r.yaml:16:35: rules[0]: unknown value 'rihgt' of output 'force'; did you mean 'right'? "
        "(a number or a term: left, right)",
        "r.yaml:16:45: rules[0]: unknown output 'valeu'; did you mean 'value'? (outputs: force, value)"]


def test_file_level_problems():
    text = HEAD.replace("mean: -0.5", "mean: -5").replace("rules:\n", "rulez:\n") + "  - x\n"
    assert problems(text) == [
        "r.yaml:1:1: rules: required key is missing",
        "r.yaml:15:1: rulez: unknown key 'rulez'; did you mean 'rules'?"]
    text = HEAD.replace("mean: -0.5", "mean: -5").replace("neg: {mean: -1", "any: {mean: -1")
    assert problems(text + "  - {if: {angle: pos}, then: {force: 1, value: 0}}\n") == [
        "r.yaml:5:19: inputs.angle.terms.neg.mean: -5 is outside the range [-1, 1]",
        "r.yaml:10:7: inputs.velocity.terms.any: 'any' is reserved: it is the term of an input that a rule leaves out"]


def test_a_missing_file():
    with pytest.raises(RuleError) as info:
        load_rules("/nonexistent/r.yaml")
    assert str(info.value) == "/nonexistent/r.yaml:1:1: file: cannot read: No such file or directory"
