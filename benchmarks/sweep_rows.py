"""A sweep over rates as rows of shared jobs (animat/row_params.py): Sutton's single-presentation
random walk, ``scenarios/ch2_random_walk_single.yaml`` (11 λ × 13 α = 143 cells), run in this
process with its cells merged into jobs of up to 1,024 rows and with one job per cell
(``--batch`` = the runs of a cell), alternately, in CPU time. Checks first that both write the same
metrics.csv, byte for byte, then prints the merged run's time over the other's::

    RATIO sweep_rows_ch2_single ...

    .venv/bin/python benchmarks/sweep_rows.py [--runs 30] [--repeats 3]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from ratios import cpu, ratio_line

from animat.dsl import load_scenario
from animat.runs import new_run_dir, run_scenario

FILE = Path(__file__).resolve().parent.parent / "scenarios" / "ch2_random_walk_single.yaml"


def timed(runs: int, batch: int | None, root: Path) -> tuple[float, bytes]:
    scenario = load_scenario(str(FILE), [f"runs={runs}"])
    out = new_run_dir(scenario, root)
    t0 = cpu()
    run_scenario(scenario, {"file": str(FILE), "text": FILE.read_text()}, out, workers=1, batch=batch,
                 progress=False, figures=False)
    return cpu() - t0, (out / "metrics.csv").read_bytes()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=30, help="runs per cell (the file has 100)")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        ratios = []
        for i in range(args.repeats):
            merged, a = timed(args.runs, None, Path(tmp) / f"m{i}")
            apart, b = timed(args.runs, args.runs, Path(tmp) / f"a{i}")
            assert a == b, "merging the cells changed metrics.csv"
            ratios.append(merged / apart)
            print(f"143 cells × {args.runs} runs: merged {merged:.1f} s, one job per cell {apart:.1f} s (CPU)")
    print(ratio_line("sweep_rows_ch2_single", ratios))


if __name__ == "__main__":
    main()
