"""``--set`` with a typo in a module or param name, over every shipped scenario: never a traceback, and
the nearest existing name suggested (issue 31: ``agent.modules.critc.lr=0.1`` used to create a module
``critc`` and report only that its ``type`` was missing)."""

from __future__ import annotations

import json
import random
import string
from pathlib import Path

import pytest

from animat.dsl import ScenarioError
from animat.dsl.loader import load_file
from animat.dsl.validate import prepare

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))


def _typo(name: str, rng: random.Random) -> str:
    """One edit of ``name``: a letter inserted, dropped, changed, or two neighbours swapped."""
    i = rng.randrange(len(name))
    kind = rng.choice(["insert", "drop", "change", "swap"] if len(name) > 1 else ["insert", "change"])
    letter = rng.choice(string.ascii_lowercase)
    if kind == "insert":
        return name[:i] + letter + name[i:]
    if kind == "drop":
        return name[:i] + name[i + 1:]
    if kind == "change":
        return name[:i] + letter + name[i + 1:]
    i = min(i, len(name) - 2)
    return name[:i] + name[i + 1] + name[i] + name[i + 2:]


def _cases(n: int, seed: int) -> list[tuple[Path, str, str]]:
    """``n`` (scenario, override, the name the typo came from), module names and param keys alike."""
    rng = random.Random(seed)
    targets = []
    for path in SCENARIOS:
        data = load_file(str(path)).data
        modules = data["agent"]["modules"]
        for m, spec in modules.items():
            for key, value in spec.items():
                if key not in ("type", "inputs", "use"):
                    targets.append((path, ["agent", "modules", m, key], value, 3, list(modules)))
                    targets.append((path, ["agent", "modules", m, key], value, 4, list(spec)))
        for key, value in data["world"].items():
            if key != "type":
                targets.append((path, ["world", key], value, 1, list(data["world"])))
    cases = []
    while len(cases) < n:
        path, parts, value, at, siblings = rng.choice(targets)
        name = parts[at - 1] if at - 1 < len(parts) else parts[-1]
        wrong = _typo(name, rng)
        if wrong in siblings or not wrong or not wrong.isidentifier():
            continue  # another existing key, or not a name: not a typo of one
        bad = list(parts)
        bad[at - 1] = wrong
        cases.append((path, f"{'.'.join(bad)}={json.dumps(value)}", name))
    return cases


def _fuzz(n: int, seed: int) -> tuple[int, list[str]]:
    """(how many cases got a suggestion of the right name, the cases that did not)"""
    right, missed = 0, []
    for path, override, name in _cases(n, seed):
        try:
            prepare(load_file(str(path)), [override])
        except ScenarioError as exc:
            if f"did you mean '{name}'?" in str(exc):
                right += 1
            else:
                missed.append(f"{path.name} --set {override}: {exc}")
            continue
        missed.append(f"{path.name} --set {override}: accepted")
    return right, missed


def test_a_misspelt_module_name_suggests_the_module(tmp_path):
    path = ROOT / "scenarios" / "ch2_random_walk_repeated.yaml"
    with pytest.raises(ScenarioError) as err:
        prepare(load_file(str(path)), ["agent.modules.critc.lr=0.1"])
    assert str(err.value) == ("--set:1:1: agent.modules.critc: no key 'critc' in agent.modules; did you mean "
                              "'critic'? (as a new key: agent.modules.critc.type: required key is missing)")


def test_a_two_letter_param_one_letter_off_is_suggested():
    path = ROOT / "scenarios" / "ch2_random_walk_repeated.yaml"
    with pytest.raises(ScenarioError) as err:
        prepare(load_file(str(path)), ["agent.modules.critic.lx=0.1"])
    assert str(err.value) == "--set:1:1: agent.modules.critic.lx: unknown key 'lx'; did you mean 'lr'?"


def test_a_new_module_with_no_near_name_is_reported_as_it_is():
    path = ROOT / "scenarios" / "ch2_random_walk_repeated.yaml"
    with pytest.raises(ScenarioError) as err:
        prepare(load_file(str(path)), ["agent.modules.extra.lr=0.1"])
    assert str(err.value) == "--set:1:24: agent.modules.extra.type: required key is missing"


def test_set_typo_fuzz_short():
    right, missed = _fuzz(200, seed=31)
    assert right >= 0.95 * 200, "\n".join(missed)


@pytest.mark.slow
def test_set_typo_fuzz_1000():
    right, missed = _fuzz(1000, seed=1031)
    assert right >= 0.95 * 1000, f"{right}/1000\n" + "\n".join(missed)
