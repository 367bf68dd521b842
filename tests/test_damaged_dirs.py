"""Damaged run and tuning directories (issue 26): whatever is wrong with a file in one — truncated, empty,
random bytes, another encoding, a JSON value of the wrong type, a file swapped in from another run or
deleted — ``run --resume``, ``report``, ``compare``, ``explain --run`` and ``tune --resume`` end in a
located error (exit 2) or a correct result (exit 0), never a traceback (exit 3, or an exception out of
the command).

The default suite draws 20 damages; the slow one 1,000. Each damage is drawn from its own seeded stream,
so a failure names a case that reruns alone: ``pytest tests/test_damaged_dirs.py -k 'case and 417'``."""

from __future__ import annotations

import json
import random
import shutil
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

sys.path.insert(0, str(Path(__file__).resolve().parent / "tune"))

from test_rundir import SMALL  # noqa: E402

from animat.cli.main import app  # noqa: E402
from animat.dsl import load_scenario_text  # noqa: E402
from animat.runs import new_run_dir, run_scenario  # noqa: E402

KINDS = ["truncate", "empty", "random_bytes", "utf16", "latin1", "wrong_type", "swap", "delete"]


def _run_dir(tmp: Path, text: str) -> Path:
    scenario = load_scenario_text(text, str(tmp / "s.yaml"))
    out = new_run_dir(scenario, tmp / "runs")
    run_scenario(scenario, {"file": str(tmp / "s.yaml"), "text": text}, out, workers=1, progress=False,
                 figures=False)
    return out


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> dict[str, Path]:
    """Two complete run directories (the second a different scenario, to swap files from) and, where
    optuna is installed, a complete tuning directory."""
    tmp = tmp_path_factory.mktemp("pristine")
    dirs = {"run": _run_dir(tmp / "a", SMALL), "other": _run_dir(tmp / "b", SMALL.replace("lam: 0.5", "lam: 0.9"))}
    try:
        import optuna  # noqa: F401
    except ImportError:
        return dirs
    from test_tune import write

    path = write(tmp, settings=2, sampler="random", trials=10)
    result = CliRunner().invoke(app, ["tune", str(path), "--out", str(tmp / "tuned"), "-q"])
    assert result.exit_code == 0, result.output
    (dirs["tune"],) = (tmp / "tuned").glob("*/*")
    return dirs


def _files(root: Path) -> list[Path]:
    return sorted(p for p in root.rglob("*") if p.is_file() and not p.name.startswith(".lock"))


def _wrong_type(data, rng: random.Random):
    """``data`` with one value somewhere replaced by a value of another JSON type."""
    if isinstance(data, dict) and data:
        key = rng.choice(sorted(data))
        data[key] = _wrong_type(data[key], rng) if rng.random() < 0.5 else rng.choice([None, 3, "x", [1], {}])
    elif isinstance(data, list) and data:
        i = rng.randrange(len(data))
        data[i] = _wrong_type(data[i], rng) if rng.random() < 0.5 else rng.choice([None, 3, "x", {}])
    else:
        data = rng.choice([None, -1, "x", [], {"a": 1}, 1e308])
    return data


def damage(case: int, root: Path, other: Path) -> str:
    """Damage one file of ``root`` by case ``case``'s stream; what was done."""
    rng = random.Random(case)
    files = _files(root)
    target = rng.choice(files)
    kind = rng.choice(KINDS)
    if kind == "wrong_type" and target.suffix != ".json":
        kind = "truncate"
    raw = target.read_bytes()
    if kind == "truncate":
        target.write_bytes(raw[: rng.randrange(max(1, len(raw)))])
    elif kind == "empty":
        target.write_bytes(b"")
    elif kind == "random_bytes":
        target.write_bytes(rng.randbytes(rng.choice([1, 16, 1024])))
    elif kind in ("utf16", "latin1"):
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            text = raw.decode("latin-1")
        target.write_bytes(text.encode("utf-16") if kind == "utf16" else (text + "é").encode("latin-1", "replace"))
    elif kind == "wrong_type":
        try:
            data = json.loads(raw)
        except ValueError:
            data = {}
        target.write_text(json.dumps(_wrong_type(data, rng)))
    elif kind == "swap":
        peer = other / target.relative_to(root)
        if peer.is_file():
            shutil.copyfile(peer, target)
        else:
            target.write_bytes(rng.choice(_files(other)).read_bytes())
    else:
        target.unlink()
    return f"{kind} {target.relative_to(root)}"


def _commands(which: str, d: Path, other: Path, tmp: Path) -> list[list[str]]:
    if which == "tune":
        return [["tune", "--resume", str(d), "-q"], ["report", str(d)]]
    return [["run", "--resume", str(d), "--quiet", "--no-figures", "--workers", "1"], ["report", str(d)],
            ["compare", str(other), str(d), "-o", str(tmp / "compare.png")],
            ["explain", "--run", str(d), "--trial", "2", "-o", str(tmp / "tick.svg")]]


def check(case: int, pristine: dict[str, Path], tmp: Path) -> None:
    which = ["run", "tune"][case % 2] if "tune" in pristine else "run"
    d = Path(shutil.copytree(pristine[which], tmp / "damaged"))
    other = pristine["other"] if which == "run" else pristine["run"]
    what = damage(case, d, other)
    for args in _commands(which, d, pristine["other"], tmp):
        result = CliRunner().invoke(app, args)
        said = f"case {case} ({what}): animat {' '.join(args[:2])} -> exit {result.exit_code}\n{result.output}"
        assert result.exception is None or isinstance(result.exception, SystemExit), \
            said + "".join(__import__("traceback").format_exception(result.exception))
        assert result.exit_code in (0, 2), said
        assert "Traceback" not in result.output, said


@pytest.mark.parametrize("case", range(20))
def test_a_damaged_directory_is_a_located_error_or_a_correct_result_case(case, pristine, tmp_path):
    check(case, pristine, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("case", range(20, 1000))
def test_a_thousand_damaged_directories_case(case, pristine, tmp_path):
    check(case, pristine, tmp_path)
