"""Regenerate the README's results table and frames from the output of ``beamloco reproduce``.

    python scripts/make_readme_table.py [--results results] [--files README.md] [--frames N]

    python scripts/make_readme_table.py --rejudge    # the stored metrics judged by the current checks

Replaces the text between ``<!-- beamloco:results:start -->`` and ``<!-- beamloco:results:end -->`` in each file that
has these markers with the table of ``results/results.json`` (same table as ``results/REPORT.md``, video links
pointing into ``results/``), and copies the middle frame of the first ``--frames`` modes (half size) to
``assets/frame_<mode>.png`` for the README to show (``results/`` is not committed).  Nothing here is per mode.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import re
import sys

import imageio.v3 as iio

from beamloco import cli
from beamloco.envs import render
from beamloco.versions import versions_line

ROOT = pathlib.Path(__file__).resolve().parent.parent
START, END = "<!-- beamloco:results:start -->", "<!-- beamloco:results:end -->"


def frames_table(doc: dict, frames: list[pathlib.Path]) -> str:
    """A one-row Markdown table of the copied frames, headed by mode and figure."""
    if not frames:
        return ""
    entries = {f"frame_{e['name'].lower()}.png": e for e in doc["modes"]}
    heads = [f"{entries[p.name]['name']} ({entries[p.name]['figure']})" for p in frames]
    cells = [f"![{entries[p.name]['name']}]({p.relative_to(ROOT).as_posix()})" for p in frames]
    return (f"\n| {' | '.join(heads)} |\n|{'---|' * len(frames)}\n| {' | '.join(cells)} |\n\n"
            f"Frames from the videos. The beam is coloured as in the paper, cyan at the tail (s = 0) to orange at "
            f"the head (s = L); every mode is on `{doc.get('results_dir', 'results')}/contact_sheet.png`.\n")


def _versions(doc: dict) -> str:
    """The versions the run was made under (results from before they were kept name MuJoCo only)."""
    return versions_line(doc["versions"]) if "versions" in doc else f"MuJoCo {doc['mujoco']}"


def table_block(doc: dict, results_dir: str, frames: list[pathlib.Path]) -> str:
    prefix = results_dir.rstrip("/") + "/"
    return (
        f"{START}\n"
        f"_Generated from `{prefix}results.json` by `scripts/make_readme_table.py` (run `make reproduce`, then "
        f"`make readme`): `{' '.join(doc['command'])}` on {doc['generated']}, {_versions(doc)}, "
        f"{cli.verdict_summary(doc)}, {doc['wall_seconds']:.0f} s wall time. A mode passes on the paper's "
        "qualitative outcome; the paper's figures are measured beside the paper's value, confirmed or not (with the "
        "reason and the measurement behind it), never a failure. "
        "Real-time factor = simulated time / wall time of the simulation steps._\n\n"
        f"{cli.results_table(doc, link_prefix=prefix, readme='')}"
        f"{frames_table(doc, frames)}"
        f"{END}"
    )


def copy_frames(doc: dict, results: pathlib.Path, n: int) -> list[pathlib.Path]:
    written = []
    for entry in [e for e in doc["modes"] if e.get("frame")][:n]:
        frame = iio.imread(results / entry["frame"])
        path = ROOT / "assets" / f"frame_{entry['name'].lower()}.png"
        render.write_png(path, render.downscale(frame, 2))
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", default="results", help="folder written by `beamloco reproduce`")
    parser.add_argument("--files", nargs="+", default=["README.md"],
                        help="files whose marked block is replaced (those without the markers are left alone)")
    parser.add_argument("--frames", type=int, default=2, help="frames copied to assets/ (first N modes)")
    parser.add_argument("--rejudge", action="store_true",
                        help="judge the stored metrics by the registered specs' current checks (after a change of "
                        "the checks alone, without re-running); the table's header says so")
    args = parser.parse_args(argv)
    results = pathlib.Path(args.results)
    if not results.is_absolute():
        results = ROOT / results
    doc = json.loads((results / "results.json").read_text())
    if args.rejudge:
        doc = cli.rejudge(doc)
        doc["command"] = [*doc["command"], "(verdicts judged again on its stored metrics by the current checks: "
                          "scripts/make_readme_table.py --rejudge)"]
    doc["results_dir"] = args.results.rstrip("/")
    frames = copy_frames(doc, results, args.frames)
    block = table_block(doc, args.results, frames)
    pattern = re.compile(re.escape(START) + ".*?" + re.escape(END), re.S)
    updated = []
    for name in args.files:
        path = ROOT / name
        if not path.exists():
            continue
        text = path.read_text()
        if START in text and END in text:
            path.write_text(pattern.sub(lambda _: block, text))
            updated.append(path.name)
    print(f"table updated in: {', '.join(updated) or '(no file with markers)'}; frames: "
          f"{', '.join(str(p.relative_to(ROOT)) for p in frames) or '(none)'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
