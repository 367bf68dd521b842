"""One self-contained HTML page for a run directory: ``animat report DIR``.

The page (``DIR/report.html``) shows the scenario's name and ``about``, how the run
went, the metrics (one row per sweep cell for sweeps), the ``expect`` verdicts, every
figure (embedded as base64 PNG, so the file can be mailed or attached on its own), the
resolved scenario and the commands to resume or re-run it. It reads only what
:mod:`animat.runs` wrote: ``summary.json`` (required), ``scenario.yaml``, ``run.json``
and ``figures/*.png``.
"""

from __future__ import annotations

import base64
import html
import json
import math
import shlex
from pathlib import Path
from typing import Any

import yaml

from .rundir import atomic_write

CSS = """
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif; color: #222;
       max-width: 72rem; margin: 2rem auto; padding: 0 1rem; }
h1 { font-size: 1.6rem; margin-bottom: .2rem; }
h2 { font-size: 1.2rem; margin-top: 2rem; border-bottom: 1px solid #ddd; padding-bottom: .2rem; }
.about { color: #444; max-width: 55rem; }
table { border-collapse: collapse; margin: .5rem 0; }
th, td { border: 1px solid #ddd; padding: .25rem .6rem; text-align: left; vertical-align: top; }
th { background: #f4f4f4; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.facts th { background: none; border: none; padding-left: 0; color: #555; }
table.facts td { border: none; }
.pass { background: #e3f4e1; color: #185c12; font-weight: 600; }
.fail { background: #fbe3e1; color: #8c1a10; font-weight: 600; }
.complete { color: #185c12; font-weight: 600; }
.interrupted { color: #9a5b00; font-weight: 600; }
.thesis { color: #555; font-style: italic; }
.note { color: #777; }
figure { margin: 1rem 0; }
figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { color: #555; font-size: .9rem; }
pre { background: #f7f7f7; border: 1px solid #e4e4e4; padding: .8rem; overflow-x: auto;
      font-size: 13px; line-height: 1.35; }
footer { margin-top: 2.5rem; border-top: 1px solid #ddd; padding-top: .6rem; color: #555; }
footer code { background: #f4f4f4; padding: .1rem .3rem; }
"""


def esc(x: Any) -> str:
    """Any value as escaped HTML text."""
    return html.escape(str(x), quote=True)


def _num(x: Any) -> str:
    """A number (or list of numbers) for a table cell; ``None`` (NaN in the JSON) as a dash."""
    if x is None:
        return "—"
    if isinstance(x, bool):
        return str(x).lower()
    if isinstance(x, float):
        return "nan" if math.isnan(x) else f"{x:.4g}"
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(_num(v) for v in x) + "]"
    return str(x)


def _param(x: Any) -> str:
    """A sweep value as written (``0.0`` stays ``0.0``); lists and mappings as YAML flow."""
    if isinstance(x, str):
        return x
    if isinstance(x, (list, dict)):
        return json.dumps(x, ensure_ascii=False)
    return _num(x) if x is None or isinstance(x, bool) else repr(x)


def _seconds(x: Any) -> str:
    if not isinstance(x, (int, float)) or isinstance(x, bool):
        return "—"
    if x >= 120:
        return f"{x / 60:.1f} min ({x:.0f} s)"
    return f"{x:.3g} s" if x < 10 else f"{x:.1f} s"


def _labels(paths: list[str]) -> dict[str, str]:
    """Short names of sweep params: the shortest dotted suffix that is still unique."""
    out = {}
    for p in paths:
        parts = p.split(".")
        for k in range(1, len(parts) + 1):
            short = ".".join(parts[-k:])
            if sum(1 for q in paths if q == short or q.endswith("." + short)) <= 1:
                break
        out[p] = short
    return out


def _read_yaml(path: Path) -> tuple[str, dict]:
    """A YAML file for display, and its data (``{}`` when missing or unreadable).

    The text is the data dumped again with ``allow_unicode`` (``scenario.yaml`` is
    written with ``λ`` as ``\\u03BB``), or the file as it is when it does not parse.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return "", {}
    try:
        data = yaml.safe_load(text)
    except (yaml.YAMLError, RecursionError):
        return text, {}
    if not isinstance(data, dict):
        return text, {}
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100), data


def _read_json(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


# ----------------------------------------------------------------------------- sections


def _facts(summary: dict, scenario: dict, meta: dict, run_dir: Path) -> str:
    status = str(summary.get("status", "unknown"))
    rows = [("status", f'<span class="{esc(status)}">{esc(status)}</span>'),
            ("seed", esc(summary.get("seed", "—"))),
            ("runs", esc(summary.get("runs", "—")))]
    cells = summary.get("cells") or []
    if cells:
        rows.append(("sweep cells", esc(len(cells))))
    elapsed = summary.get("elapsed_s")
    rows.append(("elapsed", esc(_seconds(elapsed))))
    if meta.get("file"):
        rows.append(("scenario file", f"<code>{esc(meta['file'])}</code>"))
    extras = [f"--set {s}" for s in meta.get("sets") or []]
    if meta.get("quick"):
        extras.insert(0, "--quick")
    if extras:
        rows.append(("overrides", f"<code>{esc(' '.join(extras))}</code>"))
    rows.append(("run directory", f"<code>{esc(run_dir)}</code>"))
    body = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in rows)
    return f'<table class="facts">{body}</table>'


def _metrics(summary: dict) -> str:
    parts = []
    metrics = summary.get("metrics") or {}
    if metrics:
        head = "<tr><th>metric</th><th>mean</th><th>sd</th><th>95% interval</th><th>n</th></tr>"
        rows = []
        for name, m in metrics.items():
            ci = m.get("ci95") or [None, None]
            rows.append(f"<tr><td>{esc(name)}</td><td class=num>{esc(_num(m.get('mean')))}</td>"
                        f"<td class=num>{esc(_num(m.get('sd')))}</td>"
                        f"<td class=num>{esc('[' + _num(ci[0]) + ', ' + _num(ci[1]) + ']')}</td>"
                        f"<td class=num>{esc(_num(m.get('n')))}</td></tr>")
        parts.append(f"<table>{head}{''.join(rows)}</table>")
    cells = summary.get("cells") or []
    if cells:
        axes: list[str] = []
        names: list[str] = []
        for c in cells:
            axes += [a for a in c.get("params", {}) if a not in axes]
            names += [n for n in c.get("metrics", {}) if n not in names]
        short = _labels(axes)
        head = "<tr><th>cell</th>" + "".join(f'<th title="{esc(a)}">{esc(short[a])}</th>'
                                             for a in axes)
        head += "".join(f"<th>{esc(n)}<br><span class=note>mean ± sd</span></th>" for n in names)
        rows = []
        for i, c in enumerate(cells):
            p, ms = c.get("params", {}), c.get("metrics", {})
            tds = [f"<td class=num>{i}</td>"]
            tds += [f"<td class=num>{esc(_param(p.get(a, '—')))}</td>" for a in axes]
            for n in names:
                m = ms.get(n)
                text = f"{_num(m.get('mean'))} ± {_num(m.get('sd'))}" if m else "—"
                tds.append(f"<td class=num>{esc(text)}</td>")
            rows.append("<tr>" + "".join(tds) + "</tr>")
        parts.append(f"<table>{head}</tr>{''.join(rows)}</table>")
    if not parts:
        return '<p class="note">No metrics were recorded.</p>'
    return "\n".join(parts)


def _curve(xs: list, ys: list, best: Any, short: dict[str, str]) -> str:
    """``x: y`` along a sweep axis, with the cell picked by ``best_over`` in brackets."""
    items = []
    for i, (x, y) in enumerate(zip(xs, ys, strict=False)):
        at = ""
        if isinstance(best, list) and i < len(best) and isinstance(best[i], dict):
            at = ", ".join(f"{short.get(k, k)}={_param(v)}" for k, v in best[i].items())
            at = f" ({at})"
        items.append(f"{_param(x)}: {_num(y)}{at}")
    return "; ".join(items)


def _observed(e: dict, short: dict[str, str]) -> str:
    obs, xs, best = e.get("observed"), e.get("x"), e.get("best")
    if isinstance(obs, list) and isinstance(xs, list) and len(xs) == len(obs):
        text = _curve(xs, obs, best, short)
    else:
        text = _param(obs) if "curve" in e else _num(obs)  # argmin/argmax: a sweep value
        if isinstance(e.get("curve"), list) and isinstance(xs, list):
            text += " — curve " + _curve(xs, e["curve"], best, short)
    out = esc(text)
    if e.get("error"):
        out += f'<br><span class="note">{esc(e["error"])}</span>'
    return out


def _verdicts(summary: dict) -> str:
    expect = summary.get("expect") or []
    if not expect:
        return '<p class="note">The scenario makes no claims (no <code>expect:</code>).</p>'
    axes = [a for c in summary.get("cells") or [] for a in c.get("params", {})]
    for e in expect:
        axes += [*e.get("where", {}), *([e["along"]] if e.get("along") else [])]
    short = _labels(list(dict.fromkeys(axes)))
    passed = sum(1 for e in expect if e.get("pass"))
    judged = summary.get("status") != "interrupted"
    head = ("<tr><th>metric</th><th>rule</th><th>where / along</th><th>thesis</th>"
            "<th>observed</th><th>verdict</th></tr>")
    rows = []
    for e in expect:
        sel = [f"{short.get(k, k)} = {_param(v)}" for k, v in (e.get("where") or {}).items()]
        if e.get("along"):
            sel.append(f"along {short.get(e['along'], e['along'])}")
        ok = bool(e.get("pass"))
        verdict = (f"<td class={'pass' if ok else 'fail'}>{'pass' if ok else 'FAIL'}</td>" if judged
                   else "<td class=interrupted>not judged</td>")
        rows.append(f"<tr><td>{esc(e.get('metric', ''))}</td><td><code>{esc(e.get('rule', ''))}"
                    f"</code></td><td>{esc(', '.join(sel)) or '—'}</td>"
                    f"<td class=thesis>{esc(e.get('thesis', ''))}</td>"
                    f"<td>{_observed(e, short)}</td>"
                    f"{verdict}</tr>")
    tally = (f"<p>Claims that hold: {passed} of {len(expect)}.</p>" if judged else
             '<p class="interrupted">The run was interrupted: the observed values are partial and no claim '
             "is judged; resume it to judge them.</p>")
    return f"{tally}<table>{head}{''.join(rows)}</table>"


def _figures(run_dir: Path, summary: dict) -> str:
    figdir = run_dir / "figures"
    found = {p.name: p for p in figdir.glob("*.png") if p.is_file()} if figdir.is_dir() else {}
    order = [n for n in summary.get("figures") or [] if n in found]
    order += sorted(n for n in found if n not in order)
    if not order:
        return ('<p class="note">No figures (run without <code>--no-figures</code> to draw them).'
                "</p>")
    out = []
    for name in order:
        data = base64.b64encode(found[name].read_bytes()).decode("ascii")
        out.append(f'<figure><img src="data:image/png;base64,{data}" alt="{esc(name)}">'
                   f"<figcaption>{esc(name)}</figcaption></figure>")
    return "\n".join(out)


def _commands(run_dir: Path, meta: dict, status: str) -> str:
    resume = f"animat run --resume {shlex.quote(str(run_dir))}"
    lines = []
    if status == "interrupted":
        lines.append(("Resume this interrupted run:", resume))
    if meta.get("file"):
        cmd = ["animat", "run", str(meta["file"])]
        if meta.get("quick"):
            cmd.append("--quick")
        for s in meta.get("sets") or []:
            cmd += ["--set", str(s)]
        if meta.get("batch"):
            cmd += ["--batch", str(meta["batch"])]
        lines.append(("Re-run from scratch (a new run directory):", shlex.join(cmd)))
    lines.append(("Rewrite this page:", f"animat report {shlex.quote(str(run_dir))}"))
    return "<br>".join(f"{esc(label)} <code>{esc(cmd)}</code>" for label, cmd in lines)


# ----------------------------------------------------------------------------- the page


def render_report(run_dir: Path) -> str:
    """The report page of ``run_dir`` as HTML text. Raises FileNotFoundError without a
    ``summary.json``."""
    run_dir = Path(run_dir)
    path = run_dir / "summary.json"
    if not path.is_file():
        raise FileNotFoundError("no summary.json")
    summary = json.loads(path.read_text(encoding="utf-8"))
    if not isinstance(summary, dict):
        raise ValueError(f"{path}: not an animat summary (a JSON {type(summary).__name__}, not an object); "
                         "the file is damaged")
    yaml_text, scenario = _read_yaml(run_dir / "scenario.yaml")
    meta = _run_meta(_read_json(run_dir / "run.json"))
    try:
        return _page(run_dir, summary, yaml_text, scenario, meta)
    except (TypeError, AttributeError, KeyError, IndexError, ValueError) as exc:
        raise ValueError(f"{path}: a value of the wrong type ({type(exc).__name__}: {exc}); the file is damaged: "
                         "re-run the scenario, or --resume it after deleting summary.json") from None


def _run_meta(meta: dict) -> dict:
    """run.json's fields the page shows, those of the wrong type dropped (the page is still drawn)."""
    out = {}
    if isinstance(meta.get("file"), str):
        out["file"] = meta["file"]
    sets = meta.get("sets")
    if isinstance(sets, list) and all(isinstance(x, str) for x in sets):
        out["sets"] = sets
    if isinstance(meta.get("quick"), bool):
        out["quick"] = meta["quick"]
    if isinstance(meta.get("batch"), int) and not isinstance(meta["batch"], bool):
        out["batch"] = meta["batch"]
    return out


def _page(run_dir: Path, summary: dict, yaml_text: str, scenario: dict, meta: dict) -> str:
    name = summary.get("scenario") or scenario.get("name") or run_dir.name
    about = scenario.get("about") or ""
    status = str(summary.get("status", "unknown"))
    resolved = (f"<pre>{esc(yaml_text)}</pre>" if yaml_text else
                '<p class="note">No scenario.yaml in the run directory.</p>')
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{esc(name)} — animat report</title>
<style>{CSS}</style>
</head>
<body>
<header>
<h1>{esc(name)}</h1>
{f'<p class="about">{esc(about)}</p>' if about else ''}
{_facts(summary, scenario, meta, run_dir)}
</header>
<section id="metrics">
<h2>Metrics</h2>
{_metrics(summary)}
</section>
<section id="expect">
<h2>Claims (expect)</h2>
{_verdicts(summary)}
</section>
<section id="figures">
<h2>Figures</h2>
{_figures(run_dir, summary)}
</section>
<section id="scenario">
<h2>Resolved scenario</h2>
{resolved}
</section>
<footer>
{_commands(run_dir, meta, status)}
</footer>
</body>
</html>
"""


def write_report(run_dir: Path) -> Path:
    """Write ``run_dir/report.html`` (one self-contained page) and return its path.

    Raises FileNotFoundError when ``run_dir`` has no ``summary.json``.
    """
    run_dir = Path(run_dir)
    text = render_report(run_dir)
    out = run_dir / "report.html"
    atomic_write(out, text)
    return out


__all__ = ["render_report", "write_report"]
