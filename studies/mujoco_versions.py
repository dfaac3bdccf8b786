"""Every mode's headline metrics under the lock and under the newest releases, side by side.

    make versions       # = beamloco study mujoco-versions --lock-python .venv/bin/python \\
                        #                                  --latest-python .venv-latest/bin/python

Runs ``beamloco reproduce --no-video`` (every mode, its paper gait, the published run's settings) once with each
Python environment, into ``results/versions/lock`` and ``results/versions/latest``, and writes the table of each
mode's checked metrics (the quantities its pass/fail and its paper figures are judged on), the verdicts and the
real-time factors under both to ``docs/mujoco-versions.md`` (+ ``.json``).  ``--lock-results`` /
``--latest-results`` take an earlier run's folder instead of running again.  Paths are relative to the working
directory (the repository root under ``make``).
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import subprocess
from typing import Any

from beamloco.studies.harness import Report, Study, progress
from beamloco.versions import versions_line


def run_reproduce(python: str, out: pathlib.Path, modes: list[str] | None) -> dict[str, Any]:
    """``python -m beamloco reproduce --no-video --out out``; its results.json (it may exit 1 on a failed mode)."""
    cmd = [python, "-m", "beamloco", "reproduce", "--no-video", "--no-progress", "--out", str(out)]
    if modes:
        cmd += ["--modes", *modes]
    progress("$ " + " ".join(cmd))
    proc = subprocess.run(cmd)
    path = out / "results.json"
    if not path.exists():
        raise SystemExit(f"{' '.join(cmd)} wrote no {path} (exit {proc.returncode})")
    return json.loads(path.read_text())


def _num(x: Any) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.4g}"


def _change(a: Any, b: Any) -> str:
    """Relative change b / a - 1, or the absolute difference where a is ~0."""
    if not isinstance(a, (int, float)) or not isinstance(b, (int, float)) or not (math.isfinite(a) and math.isfinite(b)):
        return "-"
    if abs(a) < 1e-9:
        return f"{b - a:+.2g} (abs)"
    return f"{100.0 * (b / a - 1.0):+.2f} %"


def _version(doc: dict[str, Any], name: str) -> str:
    return doc.get("versions", {}).get(name, doc.get(name, "?"))


def pairs(lock: dict[str, Any], latest: dict[str, Any]) -> list[dict[str, Any]]:
    """Every checked metric of every mode run under both: its value and verdict under each."""
    newest = {e["name"]: e for e in latest["modes"]}
    out = []
    for e in lock["modes"]:
        f = newest.get(e["name"])
        if f is None:
            continue
        checks_b = {c["metric"]: c for c in f["checks"]}
        for c in e["checks"]:
            d = checks_b.get(c["metric"], {})
            out.append(dict(mode=e["name"], metric=c["metric"], expected=c["expected"], lock=c["measured"],
                            newest=d.get("measured"), verdict_lock=c["verdict"], verdict_newest=d.get("verdict")))
    return out


def table(lock: dict[str, Any], latest: dict[str, Any]) -> list[str]:
    """One row per checked metric of every mode: value under each, change, verdicts; then real-time factors."""
    a_label, b_label = f"lock (MuJoCo {_version(lock, 'mujoco')})", f"newest (MuJoCo {_version(latest, 'mujoco')})"
    lines = [f"| Mode | Checked metric | {a_label} | {b_label} | Change | Verdict: lock / newest |",
             "|---|---|---:|---:|---:|---|"]
    for p in pairs(lock, latest):
        verdict = f"{p['verdict_lock']} / {p['verdict_newest'] or '-'}"
        if p["verdict_lock"] != p["verdict_newest"]:
            verdict = f"**{verdict}**"
        lines.append(f"| {p['mode']} | {p['metric']} ({p['expected']}) | {_num(p['lock'])} | {_num(p['newest'])} | "
                     f"{_change(p['lock'], p['newest'])} | {verdict} |")
    newest = {e["name"]: e for e in latest["modes"]}
    rtf_rows = [f"| {e['name']} | {_num(e['real_time_factor'])}x | {_num(f['real_time_factor'])}x | "
                f"{_change(e['real_time_factor'], f['real_time_factor'])} |"
                for e in lock["modes"] if (f := newest.get(e["name"])) is not None]
    lines += ["", "Real-time factors (simulated time / wall time of the steps, one process, same machine):", "",
              f"| Mode | {a_label} | {b_label} | Change |", "|---|---:|---:|---:|", *rtf_rows]
    return lines


def document(lock: dict[str, Any], latest: dict[str, Any]) -> list[str]:
    changed = sum(p["verdict_lock"] != p["verdict_newest"] for p in pairs(lock, latest))
    return [
        "# What the newest MuJoCo changes",
        "",
        "Every mode run with its paper gait (`beamloco reproduce --no-video`) under the lock and under the newest "
        "releases, on the same machine one after the other; made by `make versions`.",
        "",
        f"- Lock: {versions_line(lock['versions'])}; {lock['generated']}; {lock['n_passed']} of {lock['n_modes']} "
        f"modes pass.",
        f"- Newest: {versions_line(latest['versions'])}; {latest['generated']}; {latest['n_passed']} of "
        f"{latest['n_modes']} modes pass.",
        f"- Verdicts that differ: {changed}.",
        "",
        *table(lock, latest),
    ]


def _measure(args: argparse.Namespace) -> Report:
    docs = []
    for given, python, label in ((args.lock_results, args.lock_python, "lock"),
                                 (args.latest_results, args.latest_python, "latest")):
        if given is not None:
            docs.append(json.loads((given / "results.json").read_text()))
        else:
            docs.append(run_reproduce(python, args.work / label, args.modes))
    lock, latest = docs
    summary = {k: {"versions": d["versions"], "generated": d["generated"], "n_passed": d["n_passed"],
                   "n_modes": d["n_modes"]} for k, d in (("lock", lock), ("newest", latest))}
    return Report(document(lock, latest), {**summary, "checked_metrics": pairs(lock, latest)})


def _arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--lock-python", default=".venv/bin/python", help="the lock's interpreter (default: %(default)s)")
    ap.add_argument("--latest-python", default=".venv-latest/bin/python",
                    help="the newest releases' interpreter (default: %(default)s)")
    ap.add_argument("--lock-results", type=pathlib.Path, help="an earlier lock run's folder (results.json)")
    ap.add_argument("--latest-results", type=pathlib.Path, help="an earlier newest-releases run's folder")
    ap.add_argument("--modes", nargs="+", help="only these modes (default: all)")
    ap.add_argument("--work", type=pathlib.Path, default=pathlib.Path("results/versions"),
                    help="where the runs write (default: %(default)s)")


STUDY = Study(
    name="mujoco-versions",
    measures="Every mode's checked metrics, verdicts and real-time factors under the lock and the newest releases.",
    writes="docs/mujoco-versions.md (+ .json); the runs' results in --work",
    out="docs/mujoco-versions.md",
    arguments=_arguments,
    measure=_measure,
    doc=__doc__,
)
