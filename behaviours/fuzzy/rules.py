"""The rule language: linguistic variables with Gaussian terms, zero-order Sugeno rules.

A rule file is YAML with three top-level keys (``docs/fuzzy-rules.md`` is the user's
guide)::

    inputs:                      # in the order of the coder's input vector x
      angle:
        range: [-0.21, 0.21]
        terms:
          neg:  {mean: -0.1, width: 0.05}
          zero: {mean: 0.0, width: 0.05}
          pos:  {mean: 0.1, width: 0.05}
        any_width: 2.1           # optional: the width of 'any' (default 10 × the range)
    outputs:
      force: {range: [-10, 10], terms: {left: -10, right: 10}}   # range and terms optional
    rules:
      - {if: {angle: pos, velocity: pos}, then: {force: 10}}
      - {if: {angle: neg}, then: {force: left}, weight: 0.5}
      - "if angle is zero and velocity is neg then force is -5"
      - "if angle is zero and velocity is pos then force is 5 with weight 0.5"

A term is a Gaussian membership function μ(x) = exp(−½ ((x − mean)/width)²).
A rule is a conjunction ("and", no "not", no "or") of one term per input it
names; an input it leaves out is read as the term ``any``: a Gaussian at the
middle of the range, ``any_width`` wide (10 × the range by default, so that
μ ≥ 0.9987 everywhere in the range). ``then`` gives every output a constant
(a number or one of the output's named terms): zero-order Sugeno. ``weight``
(default 1, > 0) scales the rule's firing strength; only ratios of weights
matter. What the rules compute is :func:`animat.behaviours.fuzzy.evaluate`.

Errors are located like a scenario's (``animat.dsl.errors``): file, line,
column, the key path of the rule (``rules[3].if.angle``), what was expected and
the nearest valid name. In a text rule the column is the offending word's.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from animat.dsl.errors import Problem, ScenarioError, suggest
from animat.dsl.loader import Document, load_text, read_file

ANY = "any"  # the term of an input that a rule leaves out
ANY_FACTOR = 10.0  # default width of 'any', in ranges
WORD = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class RuleError(ScenarioError):
    """Problems with a rule file, each located at file:line:column."""


# ----------------------------------------------------------------------------- the rule base


@dataclass(frozen=True)
class Term:
    """A Gaussian membership function exp(−½ ((x − mean)/width)²)."""

    name: str
    mean: float
    width: float


@dataclass(frozen=True)
class InputVariable:
    """A linguistic input: its range, its named terms and the width of ``any``."""

    name: str
    low: float
    high: float
    terms: dict[str, Term]
    any_width: float

    @property
    def any_term(self) -> Term:
        return Term(ANY, 0.5 * (self.low + self.high), self.any_width)

    def term(self, name: str) -> Term:
        return self.any_term if name == ANY else self.terms[name]


@dataclass(frozen=True)
class OutputVariable:
    """A rule output: an optional range (for plots) and named constants."""

    name: str
    low: float | None = None
    high: float | None = None
    terms: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Rule:
    """``if`` one term per named input ``then`` one constant per output, with a weight."""

    conditions: dict[str, str]  # input name -> term name; inputs left out are 'any'
    consequents: dict[str, float]  # output name -> constant
    weight: float = 1.0


@dataclass(frozen=True)
class RuleBase:
    """A zero-order Sugeno rule base: inputs (in the order of x), outputs, rules."""

    inputs: tuple[InputVariable, ...]
    outputs: tuple[OutputVariable, ...]
    rules: tuple[Rule, ...]
    file: str = "<rules>"
    about: str = ""

    @property
    def input_names(self) -> list[str]:
        return [v.name for v in self.inputs]

    @property
    def output_names(self) -> list[str]:
        return [v.name for v in self.outputs]

    def term_of(self, rule: Rule, j: int) -> Term:
        """The term rule ``rule`` uses for input ``j`` (``any`` when it leaves it out)."""
        var = self.inputs[j]
        return var.term(rule.conditions.get(var.name, ANY))

    def text(self, rule: Rule) -> str:
        """The rule as a sentence of the text form."""
        conds = [f"{v.name} is {rule.conditions[v.name]}" for v in self.inputs if v.name in rule.conditions]
        then = " and ".join(f"{o} is {_num(rule.consequents[o])}" for o in self.output_names)
        head = "if " + " and ".join(conds) if conds else "always"
        weight = f" with weight {_num(rule.weight)}" if rule.weight != 1.0 else ""
        return f"{head} then {then}{weight}"

    def to_data(self) -> dict[str, Any]:
        """Plain data in the structured form; ``load_rules_text(yaml.safe_dump(...))`` gives it back."""
        inputs = {v.name: {"range": [v.low, v.high],
                           "terms": {t.name: {"mean": t.mean, "width": t.width} for t in v.terms.values()},
                           "any_width": v.any_width} for v in self.inputs}
        outputs: dict[str, Any] = {}
        for o in self.outputs:
            spec: dict[str, Any] = {}
            if o.low is not None:
                spec["range"] = [o.low, o.high]
            if o.terms:
                spec["terms"] = dict(o.terms)
            outputs[o.name] = spec
        rules = []
        for r in self.rules:
            item: dict[str, Any] = {"if": dict(r.conditions), "then": dict(r.consequents)}
            if r.weight != 1.0:
                item["weight"] = r.weight
            rules.append(item)
        data: dict[str, Any] = {"about": self.about} if self.about else {}
        data.update(inputs=inputs, outputs=outputs, rules=rules)
        return data

    def dump(self) -> str:
        return yaml.safe_dump(self.to_data(), sort_keys=False, allow_unicode=True, default_flow_style=None,
                              width=120)


def _num(x: float) -> str:
    return f"{x:g}" if float(x) == float(f"{x:g}") else repr(float(x))


# ----------------------------------------------------------------------------- the file's schema


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class TermSpec(_Strict):
    mean: float = Field(description="centre of the Gaussian membership function")
    width: float = Field(gt=0.0, description="its standard deviation")


class InputSpec(_Strict):
    range: list[float] = Field(min_length=2, max_length=2, description="[low, high] of the variable")
    terms: dict[str, TermSpec] = Field(description="term name -> {mean, width}")
    any_width: float | None = Field(None, gt=0.0, description="width of the term 'any' (default 10 × the range)")


class OutputSpec(_Strict):
    range: list[float] | None = Field(None, min_length=2, max_length=2, description="[low, high] (for plots)")
    terms: dict[str, float] = Field(default_factory=dict, description="named constants: term -> value")


class RuleFileSpec(_Strict):
    about: str = Field("", description="what the rules say, in a sentence")
    inputs: dict[str, InputSpec] = Field(description="linguistic inputs, in the order of the coder's input x")
    outputs: dict[str, OutputSpec | None] = Field(description="outputs; every rule gives each a constant")
    rules: list[Any] = Field(description="structured {if, then, weight} mappings or 'if ... then ...' text")
    extracted: dict[str, Any] | None = Field(None, description="written by `animat fuzzy extract`: where the rules "
                                             "came from and what they cannot say; not read")


# ----------------------------------------------------------------------------- loading


def load_rules(path: str) -> RuleBase:
    """Read and check a rule file; raises :class:`RuleError` listing every problem."""
    try:
        text = read_file(path)
    except ScenarioError as exc:
        raise RuleError(exc.problems) from None
    return load_rules_text(text, str(path))


def load_rules_text(text: str, file: str = "<rules>") -> RuleBase:
    """Parse rule-file text (``file`` names it in errors)."""
    try:
        doc = load_text(text, file)
    except ScenarioError as exc:
        raise RuleError(exc.problems) from None
    return _Parser(doc, text.splitlines()).parse()


class _Parser:
    def __init__(self, doc: Document, lines: list[str]):
        self.doc, self.lines = doc, lines
        self.problems: list[Problem] = []

    def fail(self, path: tuple, message: str, key: bool = False) -> None:
        self.problems.append(self.doc.problem(path, message, key=key))

    def parse(self) -> RuleBase:
        from animat.dsl.validate import pydantic_problems

        doc = self.doc
        if not isinstance(doc.data, dict):
            raise RuleError([doc.problem((), "expected a mapping with inputs:, outputs: and rules:")])
        try:
            spec = RuleFileSpec.model_validate(doc.data)
        except ValidationError as exc:
            raise RuleError(pydantic_problems(exc, doc, (), RuleFileSpec)) from None
        inputs = self._inputs(spec)
        outputs = self._outputs(spec)
        if not spec.rules:
            self.fail(("rules",), "at least one rule is needed")
        rules = [r for i, item in enumerate(spec.rules) if (r := self._rule(i, item, inputs, outputs)) is not None]
        if self.problems:
            raise RuleError(self.problems)
        return RuleBase(tuple(inputs.values()), tuple(outputs.values()), tuple(rules), doc.file, spec.about)

    # -------------------------------------------------------------- variables

    def _name(self, path: tuple, name: str, what: str) -> bool:
        if not WORD.match(name):
            self.fail(path, f"{what} '{name}' must be one word (letters, digits and _, not starting with a digit)",
                      key=True)
            return False
        return True

    def _inputs(self, spec: RuleFileSpec) -> dict[str, InputVariable]:
        out = {}
        if not spec.inputs:
            self.fail(("inputs",), "at least one input is needed")
        for name, v in spec.inputs.items():
            path = ("inputs", name)
            ok = self._name(path, name, "input name")
            low, high = v.range
            if not low < high:
                self.fail(path + ("range",), f"expected [low, high] with low < high, got [{_num(low)}, {_num(high)}]")
                ok = False
            if not v.terms:
                self.fail(path + ("terms",), "at least one term is needed")
            terms = {}
            for tname, t in v.terms.items():
                tpath = path + ("terms", tname)
                if tname == ANY:
                    self.fail(tpath, "'any' is reserved: it is the term of an input that a rule leaves out", key=True)
                    continue
                if not self._name(tpath, tname, "term name"):
                    continue
                if ok and not low <= t.mean <= high:
                    self.fail(tpath + ("mean",), f"{_num(t.mean)} is outside the range [{_num(low)}, {_num(high)}]")
                terms[tname] = Term(tname, float(t.mean), float(t.width))
            if ok:
                width = v.any_width if v.any_width is not None else ANY_FACTOR * (high - low)
                out[name] = InputVariable(name, float(low), float(high), terms, float(width))
        return out

    def _outputs(self, spec: RuleFileSpec) -> dict[str, OutputVariable]:
        out = {}
        if not spec.outputs:
            self.fail(("outputs",), "at least one output is needed")
        for name, o in spec.outputs.items():
            path = ("outputs", name)
            if not self._name(path, name, "output name"):
                continue
            if name in spec.inputs:
                self.fail(path, f"'{name}' is an input too; give inputs and outputs different names", key=True)
                continue
            o = o or OutputSpec()
            low, high = o.range if o.range is not None else (None, None)
            if o.range is not None and not low < high:
                self.fail(path + ("range",), f"expected [low, high] with low < high, got [{_num(low)}, {_num(high)}]")
            for tname in o.terms:
                self._name(path + ("terms", tname), tname, "term name")
            out[name] = OutputVariable(name, low, high, {k: float(v) for k, v in o.terms.items()})
        return out

    # -------------------------------------------------------------- rules

    def _rule(self, i: int, item: Any, inputs: dict, outputs: dict) -> Rule | None:
        path = ("rules", i)
        n0 = len(self.problems)
        if isinstance(item, str):
            parsed = self._text(path, item, inputs, outputs)
            if parsed is None:
                return None
            conds, cons, weight = parsed
        elif isinstance(item, dict):
            conds, cons, weight = self._structured(path, item, inputs, outputs)
        else:
            self.fail(path, "expected a rule: a mapping with if: and then:, or a text 'if ... then ...'")
            return None
        if len(self.problems) > n0:
            return None
        return Rule(conds, cons, weight)

    def _structured(self, path: tuple, item: dict, inputs: dict, outputs: dict):
        allowed = ("if", "then", "weight")
        for key in item:
            if key not in allowed:
                hint = suggest(str(key), allowed)
                listing = "" if hint else f" (expected one of: {', '.join(allowed)})"
                self.fail(path + (key,), f"unknown key '{key}'{hint}{listing}", key=True)
        for key in ("if", "then"):
            if key not in item:
                self.fail(path, f"missing required key '{key}'")
        conds: dict[str, str] = {}
        cond = item.get("if", {})
        if cond is None:
            cond = {}
        if not isinstance(cond, dict):
            self.fail(path + ("if",), "expected a mapping input -> term, e.g. {angle: pos, velocity: neg}")
        else:
            for var, term in cond.items():
                where = path + ("if", var)
                if self._condition(where, where, str(var), term, inputs):
                    conds[str(var)] = str(term)
        cons: dict[str, float] = {}
        then = item.get("then", {})
        if not isinstance(then, dict):
            self.fail(path + ("then",), "expected a mapping output -> value, e.g. {force: 10}")
        else:
            for out, value in then.items():
                where = path + ("then", out)
                v = self._consequent(where, where, str(out), value, outputs)
                if v is not None:
                    cons[str(out)] = v
            if "then" in item:
                self._complete(path + ("then",), cons, then, outputs)
        weight = 1.0
        if "weight" in item:
            weight = self._weight(path + ("weight",), item["weight"])
        return conds, cons, weight

    def _condition(self, kpath: tuple, vpath: tuple, var: str, term: Any, inputs: dict, key: bool = True) -> bool:
        if var not in inputs:
            self.fail(kpath, f"unknown input '{var}'{suggest(var, inputs)} (inputs: {', '.join(inputs)})", key=key)
            return False
        if not isinstance(term, str):
            self.fail(vpath, f"expected a term of '{var}' ({', '.join([*inputs[var].terms, ANY])}), got {term!r}")
            return False
        if term == "not" or term.startswith("not "):
            self.fail(vpath, NOT_MESSAGE)
            return False
        if term != ANY and term not in inputs[var].terms:
            terms = inputs[var].terms
            self.fail(vpath, f"unknown term '{term}' of input '{var}'{suggest(term, [*terms, ANY])} "
                      f"(terms: {', '.join([*terms, ANY])})")
            return False
        return True

    def _consequent(self, kpath: tuple, vpath: tuple, out: str, value: Any, outputs: dict,
                    key: bool = True) -> float | None:
        if out not in outputs:
            self.fail(kpath, f"unknown output '{out}'{suggest(out, outputs)} (outputs: {', '.join(outputs)})", key=key)
            return None
        if isinstance(value, bool) or value is None:
            self.fail(vpath, f"expected a number or a term of '{out}', got {value!r}")
            return None
        if isinstance(value, (int, float)):
            return float(value)
        terms = outputs[out].terms
        if isinstance(value, str):
            try:
                return float(value)
            except ValueError:
                pass
            if value in terms:
                return terms[value]
            names = f"a number or a term: {', '.join(terms)}" if terms else "a number; it has no named terms"
            self.fail(vpath, f"unknown value '{value}' of output '{out}'{suggest(value, terms)} ({names})")
            return None
        self.fail(vpath, f"expected a number or a term of '{out}', got {value!r}")
        return None

    def _complete(self, path: tuple, cons: dict, given: dict, outputs: dict) -> None:
        missing = [o for o in outputs if o not in given]
        if missing:
            self.fail(path, f"missing output{'s' if len(missing) > 1 else ''} {', '.join(repr(m) for m in missing)} "
                      "(every rule gives a value to every output)")

    def _weight(self, path: tuple, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            self.fail(path, f"expected a weight > 0, got {value!r}")
            return 1.0
        return float(value)

    # -------------------------------------------------------------- the text form

    def _column(self, path: tuple, text: str, offset: int) -> tuple[int, int]:
        """Line and column of character ``offset`` of the text rule at ``path``."""
        _, line, col = self.doc.where(path)
        if 1 <= line <= len(self.lines):
            src = self.lines[line - 1]
            start = col - 1
            if start < len(src) and src[start] in "\"'":
                start += 1
            if src[start:start + len(text)] == text:
                return line, start + offset + 1
        return line, col

    def _text(self, path: tuple, text: str, inputs: dict, outputs: dict):
        tokens = [(m.group(), m.start()) for m in re.finditer(r"\S+", text)]
        n0 = len(self.problems)

        def fail_at(k: int, message: str) -> None:
            offset = tokens[k][1] if k < len(tokens) else len(text.rstrip())
            line, col = self._column(path, text, offset)
            self.problems.append(Problem(self.doc.file, line, col, _dot(path), message))

        def word(k: int) -> str:
            return tokens[k][0] if k < len(tokens) else ""

        def low(k: int) -> str:
            return word(k).lower()

        if low(0) != "if":
            fail_at(0, f"expected 'if' at the start of a text rule, got '{word(0)}'" if tokens else
                    "expected a rule 'if INPUT is TERM and ... then OUTPUT is VALUE'")
            return None
        conds: dict[str, str] = {}
        k = 1
        while True:
            if low(k) == "not" or low(k + 2) == "not":
                fail_at(k if low(k) == "not" else k + 2, NOT_MESSAGE)
                return None
            if low(k + 1) != "is" or k + 2 >= len(tokens):
                got = " ".join(word(j) for j in range(k, min(k + 3, len(tokens)))) or "the end of the rule"
                fail_at(k, f"expected 'INPUT is TERM', got '{got}'" if k < len(tokens) else
                        "the rule ends after 'if'; expected 'INPUT is TERM'")
                return None
            var, term = word(k), word(k + 2)
            if var in conds:
                fail_at(k, f"input '{var}' is named twice in one rule (a rule gives each input one term)")
            elif var not in inputs:
                fail_at(k, f"unknown input '{var}'{suggest(var, inputs)} (inputs: {', '.join(inputs)})")
            elif term != ANY and term not in inputs[var].terms:
                terms = [*inputs[var].terms, ANY]
                fail_at(k + 2, f"unknown term '{term}' of input '{var}'{suggest(term, terms)} "
                        f"(terms: {', '.join(terms)})")
            else:
                conds[var] = term
            k += 3
            if low(k) == "and":
                k += 1
                continue
            if low(k) == "or":
                fail_at(k, OR_MESSAGE)
                return None
            if low(k) == "then":
                k += 1
                break
            fail_at(k, f"expected 'and' or 'then' after '{var} is {term}', got '{word(k)}'" if k < len(tokens)
                    else f"the rule ends after '{var} is {term}'; expected 'then OUTPUT is VALUE'")
            return None
        cons: dict[str, float] = {}
        given: dict[str, Any] = {}
        while True:
            if low(k + 1) != "is" or k + 2 >= len(tokens):
                got = " ".join(word(j) for j in range(k, min(k + 3, len(tokens))))
                fail_at(k, f"expected 'OUTPUT is VALUE', got '{got}'" if k < len(tokens) else
                        "the rule ends after 'then'; expected 'OUTPUT is VALUE'")
                return None
            out, value = word(k), word(k + 2)
            if out in given:
                fail_at(k, f"output '{out}' is given twice in one rule")
            elif out not in outputs:
                fail_at(k, f"unknown output '{out}'{suggest(out, outputs)} (outputs: {', '.join(outputs)})")
            else:
                n1 = len(self.problems)
                v = self._consequent(path, path, out, value, outputs)
                if len(self.problems) > n1:  # relocate the message onto the word
                    msg = self.problems.pop().message
                    fail_at(k + 2, msg)
                else:
                    given[out], cons[out] = value, v
            k += 3
            if low(k) == "and":
                k += 1
                continue
            break
        weight = 1.0
        if low(k) == "with":
            if low(k + 1) != "weight" or k + 2 >= len(tokens):
                fail_at(k, "expected 'with weight NUMBER' at the end of the rule")
                return None
            try:
                weight = float(word(k + 2))
            except ValueError:
                weight = -1.0
            if not weight > 0:
                fail_at(k + 2, f"expected a weight > 0, got '{word(k + 2)}'")
            k += 3
        if k < len(tokens):
            fail_at(k, f"unexpected '{word(k)}' after the consequents (outputs are joined with 'and'; "
                    "a weight is written 'with weight NUMBER')")
            return None
        if len(self.problems) == n0:
            missing = [o for o in outputs if o not in given]
            if missing:
                self.fail(path, f"missing output{'s' if len(missing) > 1 else ''} "
                          f"{', '.join(repr(m) for m in missing)} (every rule gives a value to every output)")
        return conds, cons, weight


NOT_MESSAGE = "'not' is not supported: a rule is a conjunction of terms (give the complement a term of its own)"
OR_MESSAGE = "'or' is not supported: a rule joins its conditions with 'and' (write one rule per alternative)"


def _dot(path: tuple) -> str:
    from animat.dsl.errors import dotted

    return dotted(path)
