"""Every mode's headline metrics under the lock and under the newest releases, side by side.

    make versions       # = python scripts/mujoco_versions.py --lock-python .venv/bin/python \\
                        #                                      --latest-python .venv-latest/bin/python

Runs ``beamloco reproduce --no-video`` (every mode, its paper gait, the published run's settings) once with each
Python environment, into ``results/versions/lock`` and ``results/versions/latest``, and writes the table of each
mode's checked metrics (the quantities its pass/fail and its paper figures are judged on), the verdicts and the
real-time factors under both to ``docs/mujoco-versions.md`` (and prints it).  ``--lock-results`` /
``--latest-results`` take an earlier run's folder instead of running again.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import subprocess
import sys
import time
from typing import Any

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "mujoco-versions.md"


def run_reproduce(python: str, out: pathlib.Path, modes: list[str] | None) -> dict[str, Any]:
    """``python -m beamloco reproduce --no-video --out out``; its results.json (it may exit 1 on a failed mode)."""
    cmd = [python, "-m", "beamloco", "reproduce", "--no-video", "--no-progress", "--out", str(out)]
    if modes:
        cmd += ["--modes", *modes]
    print("$", " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, cwd=ROOT)
    path = out / "results.json"
    if not path.exists():
        raise SystemExit(f"mujoco_versions.py: {' '.join(cmd)} wrote no {path} (exit {proc.returncode})")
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


def table(lock: dict[str, Any], latest: dict[str, Any]) -> list[str]:
    """One row per checked metric of every mode: value under each, change, verdicts; then real-time factors."""
    a_label, b_label = f"lock (MuJoCo {_version(lock, 'mujoco')})", f"newest (MuJoCo {_version(latest, 'mujoco')})"
    lines = [f"| Mode | Checked metric | {a_label} | {b_label} | Change | Verdict: lock / newest |",
             "|---|---|---:|---:|---:|---|"]
    newest = {e["name"]: e for e in latest["modes"]}
    rtf_rows = []
    for e in lock["modes"]:
        f = newest.get(e["name"])
        if f is None:
            continue
        checks_b = {c["metric"]: c for c in f["checks"]}
        for c in e["checks"]:
            d = checks_b.get(c["metric"], {})
            verdict = f"{c['verdict']} / {d.get('verdict', '-')}"
            if c["verdict"] != d.get("verdict"):
                verdict = f"**{verdict}**"
            lines.append(f"| {e['name']} | {c['metric']} ({c['expected']}) | {_num(c['measured'])} | "
                         f"{_num(d.get('measured'))} | {_change(c['measured'], d.get('measured'))} | {verdict} |")
        rtf_rows.append(f"| {e['name']} | {_num(e['real_time_factor'])}x | {_num(f['real_time_factor'])}x | "
                        f"{_change(e['real_time_factor'], f['real_time_factor'])} |")
    lines += ["", f"Real-time factors (simulated time / wall time of the steps, one process, same machine):", "",
              f"| Mode | {a_label} | {b_label} | Change |", "|---|---:|---:|---:|", *rtf_rows]
    return lines


def document(lock: dict[str, Any], latest: dict[str, Any], wall: float) -> str:
    from beamloco.versions import versions_line

    changed = sum(
        c["verdict"] != {d["metric"]: d for d in f["checks"]}.get(c["metric"], {}).get("verdict")
        for e in lock["modes"] for f in latest["modes"] if f["name"] == e["name"] for c in e["checks"]
    )
    return "\n".join([
        "# What the newest MuJoCo changes",
        "",
        "Every mode run with its paper gait (`beamloco reproduce --no-video`) under the lock and under the newest "
        "releases, on the same machine one after the other; made by `make versions` "
        f"(`python scripts/mujoco_versions.py`, {wall:.0f} s).",
        "",
        f"- Lock: {versions_line(lock['versions'])}; {lock['generated']}; {lock['n_passed']} of {lock['n_modes']} "
        f"modes pass.",
        f"- Newest: {versions_line(latest['versions'])}; {latest['generated']}; {latest['n_passed']} of "
        f"{latest['n_modes']} modes pass.",
        f"- Verdicts that differ: {changed}.",
        "",
        *table(lock, latest),
        "",
    ])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lock-python", default=str(ROOT / ".venv" / "bin" / "python"))
    ap.add_argument("--latest-python", default=str(ROOT / ".venv-latest" / "bin" / "python"))
    ap.add_argument("--lock-results", type=pathlib.Path, help="an earlier lock run's folder (results.json)")
    ap.add_argument("--latest-results", type=pathlib.Path, help="an earlier newest-releases run's folder")
    ap.add_argument("--modes", nargs="+", help="only these modes (default: all)")
    ap.add_argument("--work", type=pathlib.Path, default=ROOT / "results" / "versions", help="where the runs write")
    ap.add_argument("--out", type=pathlib.Path, default=OUT)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    docs = []
    for given, python, label in ((args.lock_results, args.lock_python, "lock"),
                                 (args.latest_results, args.latest_python, "latest")):
        if given is not None:
            docs.append(json.loads((given / "results.json").read_text()))
        else:
            docs.append(run_reproduce(python, args.work / label, args.modes))
    text = document(*docs, time.perf_counter() - t0)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    print(f"-> {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
