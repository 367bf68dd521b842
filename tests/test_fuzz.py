"""A property-based fuzzer of the scenario language (hypothesis).

Every shipped scenario is mutated — a value replaced by another type, a huge number, NaN or
inf, unicode or control characters, a key deleted, added or renamed, a value nested deep or
turned into a long list, a tag, an anchor and alias (looping or not), a control byte inserted
into the text, invalid UTF-8, the text cut short — and validated. The property: validation
ends (within TIME_BOUND seconds and MEMORY_BOUND of memory) either with a scenario (exit 0)
or with problems that each carry ``file:line:col`` (exit 2); anything else (exit 3) fails.
``make test`` runs a few hundred cases in-process and a few through the real CLI;
``make test-all`` runs 10,000 (``-m slow``; ``ANIMAT_FUZZ_CASES=N`` runs N). Cases are
derandomized: a failure reproduces.
"""

from __future__ import annotations

import collections
import copy
import os
import re
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from animat.dsl import ScenarioError, load_scenario

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "scenarios").glob("*.yaml"))
TEXTS = {p: p.read_text(encoding="utf-8") for p in SHIPPED}
DATA = {p: yaml.safe_load(t) for p, t in TEXTS.items()}
TIME_BOUND = 60.0  # seconds for one validation: the worst legal case (1,000 sweep values, each validated) takes
# about 5 s on a busy machine; the pathologies this bounds took minutes or never ended
MEMORY_BOUND = 3 * 2**30  # the test process's peak resident memory
LOCATED = re.compile(r"^.+:\d+:\d+: .*: .+", re.S)  # file:line:col: path: message (a path may be any key)
COUNTS: collections.Counter = collections.Counter()

TAGS = ["!!python/object:os.system", "!!python/object/apply:os.system", "!!python/name:os.system",
        "!!python/tuple", "!!float", "!!int", "!!bool", "!!binary", "!!set", "!!omap", "!!timestamp", "!!str",
        "!foo", "!<tag:x,2000:y>", "!!null", "!!map", "!!seq"]
CONTROL = [chr(c) for c in (*range(0, 9), 11, 12, *range(14, 32), 0x7F, 0x85, 0xFEFF, 0xFFFE, 0x2028)]

numbers = st.one_of(st.integers(), st.integers(min_value=-(10**40), max_value=10**40),
                    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0, -1, 10**9, 1e308, 5e-324]))
texts = st.one_of(st.text(max_size=12), st.text(alphabet=st.sampled_from(CONTROL + list("ab.:[]{}#&*!|>-")),
                                                max_size=8))
leaves = st.one_of(numbers, texts, st.booleans(), st.none(), st.sampled_from(["nan", "inf", "-inf", ".nan", "1e999"]))
values = st.recursive(leaves, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                      st.dictionaries(texts, inner, max_size=3)), max_leaves=8)


def _paths(data, path=()):
    yield path
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _paths(v, path + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _paths(v, path + (i,))


def _get(data, path):
    for p in path:
        data = data[p]
    return data


def _set(data, path, value):
    if not path:
        return value
    _get(data, path[:-1])[path[-1]] = value
    return data


DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def _dump(data) -> str:
    return yaml.dump(data, Dumper=DUMPER, sort_keys=False, allow_unicode=True, width=1000)


@st.composite
def mutants(draw) -> tuple[Path, bytes]:
    """(the shipped file it came from, the mutated file's bytes)."""
    path = draw(st.sampled_from(SHIPPED))
    kind = draw(st.sampled_from(["replace", "delete", "add", "rename", "nest", "long", "tag", "alias", "loop",
                                 "byte", "utf8", "cut", "double"]))
    text = TEXTS[path]
    if kind in ("replace", "delete", "add", "rename", "nest", "long", "double"):
        data = copy.deepcopy(DATA[path])
        paths = list(_paths(data))
        at = draw(st.sampled_from(paths))
        if kind == "replace":
            data = _set(data, at, draw(values))
        elif kind == "delete" and at:
            del _get(data, at[:-1])[at[-1]]
        elif kind == "add":
            target = _get(data, at)
            if isinstance(target, dict):
                target[draw(texts)] = draw(values)
            elif isinstance(target, list):
                target.append(draw(values))
        elif kind == "rename" and at and isinstance(at[-1], str):
            parent = _get(data, at[:-1])
            parent[draw(texts)] = parent.pop(at[-1])
        elif kind == "nest":
            depth = draw(st.integers(1, 120))
            value = _get(data, at)
            for _ in range(depth):
                value = [value] if draw(st.booleans()) else {"k": value}
            data = _set(data, at, value)
        elif kind == "long":
            data = _set(data, at, [_get(data, at)] * draw(st.integers(2, 1500)))
        elif kind == "double":  # a number blown up or made non-finite
            value = _get(data, at)
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                data = _set(data, at, draw(st.sampled_from([value * 10**30, -value, float("nan"), float("inf"),
                                                            value + 0.5, 10**100])))
        try:
            text = _dump(data)
        except (yaml.YAMLError, RecursionError, ValueError):
            text = TEXTS[path]
        return path, text.encode("utf-8", errors="surrogatepass")
    lines = text.splitlines(keepends=True)
    n = draw(st.integers(0, max(len(lines) - 1, 0)))
    line = lines[n] if lines else ""
    col = draw(st.integers(0, len(line)))
    if kind == "tag":
        colon = line.find(": ")
        col = colon + 2 if colon >= 0 else col
        line = line[:col] + draw(st.sampled_from(TAGS)) + " " + line[col:]
    elif kind == "alias":
        colon = line.find(": ")
        if colon >= 0:
            line = line[:colon + 2] + "&anc " + line[colon + 2:]
            m = draw(st.integers(0, max(len(lines) - 1, 0)))
            other = lines[m]
            c2 = other.find(": ")
            if c2 >= 0 and m != n:
                lines[m] = other[:c2 + 2] + "*anc\n"
    elif kind == "loop":
        colon = line.find(": ")
        if colon >= 0:
            line = line[:colon + 2] + "&r [*r, " + draw(st.sampled_from(["*r]", "1]", "[*r]]"])) + "\n"
    elif kind == "byte":
        line = line[:col] + draw(st.sampled_from(CONTROL)) + line[col:]
    if lines:
        lines[n] = line
    text = "".join(lines)
    data = text.encode("utf-8", errors="surrogatepass")
    if kind == "utf8":
        at = draw(st.integers(0, len(data)))
        data = data[:at] + draw(st.sampled_from([b"\xff", b"\xc3", b"\xed\xa0\x80", b"\xe9", b"\x80\x80"])) + data[at:]
    elif kind == "cut":
        data = data[:draw(st.integers(0, len(data)))]
    return path, data


def validate_bytes(origin: Path, data: bytes, tmp: Path) -> int:
    """0 or 2 as ``animat validate`` would exit; raises AssertionError on anything else."""
    target = tmp / origin.name
    target.write_bytes(data)
    rules = origin.parent / "rules"
    link = tmp / "rules"
    if rules.is_dir() and not link.exists():
        link.symlink_to(rules)
    t0 = time.perf_counter()
    try:
        load_scenario(str(target))
        code = 0
    except ScenarioError as exc:
        code = 2
        assert exc.problems, "a ScenarioError without problems"
        for p in exc.problems:
            assert LOCATED.match(str(p)), f"not located: {p!s}"
            assert p.line >= 1 and p.col >= 1, str(p)
    elapsed = time.perf_counter() - t0
    assert elapsed < TIME_BOUND, f"validation took {elapsed:.1f} s"
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    assert peak < MEMORY_BOUND, f"peak memory {peak / 2**30:.2f} GiB"
    return code


def _run(case, tmp_path_factory) -> None:
    origin, data = case
    tmp = tmp_path_factory.mktemp("fuzz", numbered=True)
    try:
        COUNTS[validate_bytes(origin, data, tmp)] += 1
    except AssertionError:
        COUNTS["other"] += 1
        raise
    COUNTS["cases"] += 1
    log = os.environ.get("ANIMAT_FUZZ_LOG")  # a long run's tally so far, for whoever watches it
    if log and COUNTS["cases"] % 250 == 0:
        Path(log).write_text(f"{COUNTS['cases']} cases, exit 0: {COUNTS[0]}, exit 2: {COUNTS[2]}, "
                             f"anything else: {COUNTS['other']}\n")


@settings(max_examples=300, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])
@given(mutants())
def test_mutants_validate_or_are_located(tmp_path_factory, case):
    _run(case, tmp_path_factory)


@pytest.mark.slow
@settings(max_examples=int(os.environ.get("ANIMAT_FUZZ_CASES", 10_000)), deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])
@given(mutants())
def test_ten_thousand_mutants(tmp_path_factory, case):
    _run(case, tmp_path_factory)


def test_counts_are_reported(capsys):
    """The tally of the runs above (in this process): cases, exit 0, exit 2, anything else."""
    if COUNTS["cases"] == 0:
        pytest.skip("no fuzz cases ran in this process")
    with capsys.disabled():
        print(f"\nfuzz: {COUNTS['cases']} cases, exit 0: {COUNTS[0]}, exit 2: {COUNTS[2]}, "
              f"anything else: {COUNTS['other']}")
    assert COUNTS["other"] == 0
    assert COUNTS[0] > 0 and COUNTS[2] > 0  # the mutants reach both outcomes


@pytest.mark.parametrize("kind, data", [
    ("tag", b"!!python/object/apply:os.system [echo hi]\n"),
    ("bell", TEXTS[SHIPPED[0]].replace("name:", 'about: "\x07"\nname:', 1).encode()),
    ("utf8", TEXTS[SHIPPED[0]].encode() + b"\nabout: \xff\n"),
    ("loop", TEXTS[SHIPPED[0]].encode() + b"\nabout: &r [*r]\n"),
    ("deep", TEXTS[SHIPPED[0]].encode() + b"\nabout: " + b"[" * 600 + b"]" * 600 + b"\n"),
    ("valid", TEXTS[SHIPPED[0]].encode()),
])
def test_the_cli_exits_0_or_2_with_located_problems(tmp_path, kind, data):
    f = tmp_path / "s.yaml"
    f.write_bytes(data)
    proc = subprocess.run([sys.executable, "-m", "animat.cli.main", "validate", str(f)], capture_output=True,
                          text=True, timeout=120)
    if kind == "valid":
        assert proc.returncode == 0, proc.stderr
        return
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert re.fullmatch(r"\d+ problems? found", lines[-1])
    for line in lines[:-1]:
        assert line.startswith(f"{f}:") and LOCATED.match(line), line
