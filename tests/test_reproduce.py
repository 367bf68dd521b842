"""animat reproduce: after a chapter, its learners on one plot."""

from animat.reproduce import COMPARE, _comparisons


def _run_dir(tmp_path, name, steps):
    d = tmp_path / name
    d.mkdir()
    rows = ["run,phase,trial,trial_steps,trial_return,truncated"]
    rows += [f"{r},main,{t},{s},-1.0,0.0" for r in range(2) for t, s in enumerate(steps)]
    (d / "metrics.csv").write_text("\n".join(rows) + "\n")
    return d


def test_chapter_5_learners_drawn_when_all_ran(tmp_path):
    figure, metric, log, names = COMPARE[5]
    done = {n: _run_dir(tmp_path, n, [10, 100, 1000]) for n in names}
    assert _comparisons(done, tmp_path) == [tmp_path / figure]
    assert (tmp_path / figure).read_bytes()[:4] == b"\x89PNG"
    missing = dict(list(done.items())[:-1])  # one learner did not run (e.g. --chapter 5 on a subset)
    (tmp_path / figure).unlink()
    assert _comparisons(missing, tmp_path) == []
    assert not (tmp_path / figure).exists()
