"""``animat report``: one self-contained HTML page from a real (tiny) run directory."""

from __future__ import annotations

import base64
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from animat.cli.main import app
from animat.report import write_report

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = "scenarios/ch2_random_walk_repeated.yaml"  # relative to ROOT, the cwd of the run


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real sweep run (7 cells x 3 runs x 20 trials), with its figure."""
    out = tmp_path_factory.mktemp("runs")
    proc = subprocess.run(
        [sys.executable, "-m", "animat.cli.main", "run", SCENARIO, "--quick", "--quiet",
         "--out", str(out), "--set", "runs=3", "--set", "schedule.trials=20", "--workers", "1"],
        cwd=ROOT, capture_output=True, text=True, timeout=300)
    run_dir = next(out.glob("*/*/summary.json")).parent
    summary = json.loads((run_dir / "summary.json").read_text())
    failed = [v["metric"] for v in summary["expect"] if not v["pass"]]
    assert proc.returncode == (1 if failed else 0), (proc.returncode, failed, proc.stderr)
    return run_dir


def test_report_page(run_dir: Path) -> None:
    result = CliRunner().invoke(app, ["report", str(run_dir)])
    assert result.exit_code == 0, result.output
    page = run_dir / "report.html"
    assert result.output.strip() == str(page)
    html = page.read_text(encoding="utf-8")
    summary = json.loads((run_dir / "summary.json").read_text())

    assert "<h1>ch2-random-walk-repeated</h1>" in html
    assert "Sutton (1988) fig. 3" in html  # the about text
    assert "runs</th><td>3</td>" in html

    # one row per sweep cell, with each metric's mean ± sd
    assert html.count("<tr><td class=num>") == len(summary["cells"]) == 7
    assert "rms_error<br>" in html and " ± " in html

    # the verdict row: metric, rule, along, thesis, coloured verdict
    verdict = summary["expect"][0]
    word = "pass" if verdict["pass"] else "FAIL"
    row = re.search(r"<tr><td>rms_error</td><td><code>mean increasing</code></td>.*?</tr>", html)
    assert row, "no verdict row"
    assert "along lam" in row.group(0)
    assert "Widrow-Hoff" in row.group(0)  # the thesis text
    assert f"<td class={word.lower()}>{word}</td>" in row.group(0)

    # the figure, embedded: a real PNG, and nothing fetched from elsewhere
    m = re.search(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    assert m, "no embedded figure"
    assert base64.b64decode(m.group(1)).startswith(b"\x89PNG\r\n\x1a\n")
    assert not re.search(r"<(script|link)\b|href=|src=\"(?!data:)", html)

    # the resolved scenario and the commands to re-run
    assert "<pre>name: ch2-random-walk-repeated" in html
    assert f"animat run {SCENARIO} --quick --set runs=3 --set schedule.trials=20" in html


def test_report_not_a_run_dir(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["report", str(tmp_path)])
    assert result.exit_code == 2
    assert str(tmp_path) in result.output
    assert "summary.json" in result.output
    assert not (tmp_path / "report.html").exists()
    with pytest.raises(FileNotFoundError):
        write_report(tmp_path)


def test_report_escapes_and_marks_interruption(tmp_path: Path) -> None:
    """Text from the files is escaped; an interrupted run says how to resume."""
    summary = {
        "scenario": "x<b>", "status": "interrupted", "seed": 0, "runs": 2,
        "metrics": {"trials": {"mean": 3.0, "sd": None, "ci95": [None, None], "n": 2}},
        "expect": [{"metric": "trials", "rule": "mean < 5", "thesis": "<script>alert(1)</script>",
                    "observed": 3.0, "pass": True}],
        "cells": [], "elapsed_s": 1.5,
    }
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    (tmp_path / "scenario.yaml").write_text("name: x\nabout: 'a & <i>b</i>'\n")
    html = write_report(tmp_path).read_text(encoding="utf-8")
    assert "<script>" not in html and "&lt;script&gt;alert(1)&lt;/script&gt;" in html
    assert "<h1>x&lt;b&gt;</h1>" in html
    assert "a &amp; &lt;i&gt;b&lt;/i&gt;" in html
    assert "<td class=interrupted>not judged</td>" in html and "<td class=pass>" not in html
    assert "no claim is judged" in html
    assert "animat run --resume" in html
    assert "No figures" in html
