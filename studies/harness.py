"""The one sweep-and-table harness of beamloco's studies.

A study (:class:`Study`) declares what it measures and what it writes, its parts -- each a function of the parsed
command line returning one or more :class:`Table` -- and, where it has them, its own options and a reading under the
tables.  A table declares its cases (the settings measured, one row each), a runner per case and a writer per row.
The harness gives every study the same command line (``--out``; ``--part``, repeatable, where it has several parts;
``--cycles`` where it declares a default number of periods; then the study's own options), the progress of each case
on stderr, the wall-time line naming the command, the Markdown report with its JSON beside it through
:func:`write_report` (which names the versions it ran under, :mod:`beamloco.versions`) and the printed report.

A study whose report is not a list of tables (the speed-error ladder, the learned-gaits table) gives its own
``measure`` instead of parts and keeps the rest.  Run one as ``beamloco study NAME`` (:mod:`beamloco.studies`) or
``STUDY.run(argv)`` from Python.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import json
import math
import operator
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from beamloco.envs.modes import MODES
from beamloco.envs.modes.spec import bench_mode
from beamloco.envs.runner import run_paper_gait
from beamloco.versions import versions_line, versions_record


# ------------------------------------------------------------------------------------------------------ declaring
@dataclasses.dataclass(frozen=True)
class Case:
    """One setting a table measures: its row label and the overrides (spec / pattern fields) it runs under."""

    label: str
    settings: dict[str, Any] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass
class Table:
    """A table of a study: ``head`` (heading, prose, the header and separator lines), ``cases`` (one row each: a
    :class:`Case` or any value the runner takes), ``run(case)`` (the measurement), ``row(case, result)`` (its
    Markdown line or lines), ``record(case, result)`` (its JSON record; default :func:`default_record`) and ``tail``
    (lines under the rows, or a function of the ``[(case, result), ...]`` measured)."""

    head: list[str]
    cases: Sequence[Any]
    run: Callable[[Any], Any]
    row: Callable[[Any, Any], str | list[str]]
    record: Callable[[Any, Any], Any] | None = None
    tail: Sequence[str] | Callable[[list[tuple[Any, Any]]], list[str]] = ()


@dataclasses.dataclass
class Report:
    """What a study measured: the Markdown lines (without the wall-time line) and the JSON data."""

    lines: list[str]
    data: Any = None


Part = Callable[[argparse.Namespace], "Table | Sequence[Table]"]


@dataclasses.dataclass(frozen=True)
class Study:
    """A study: ``name`` (``beamloco study NAME``), ``measures`` (one line), ``writes`` (the files, for ``--help``),
    ``out`` (default ``--out``; None: the study has no ``--out``), ``title(args)`` (the report's first lines),
    ``parts`` (name -> function of the parsed arguments returning the part's tables), ``default_parts`` (default:
    all), ``cycles`` (default ``--cycles``; None: no such option), ``arguments(parser)`` (the study's own options),
    ``reading(args, data)`` (lines under the parts, from every part's records), ``measure(args)`` (instead of the
    parts: the whole report), ``report_path(args)`` (default: ``--out``; None: print only), ``versions`` (further
    distributions the versions line names) and ``doc`` (the module docstring, the ``--help`` epilog)."""

    name: str
    measures: str
    writes: str
    out: str | None = None
    title: Callable[[argparse.Namespace], list[str]] | None = None
    parts: dict[str, Part] = dataclasses.field(default_factory=dict)
    default_parts: tuple[str, ...] | None = None
    cycles: float | None = None
    cycles_help: str = "periods per MuJoCo run, the first discarded"
    arguments: Callable[[argparse.ArgumentParser], None] | None = None
    reading: Callable[[argparse.Namespace, dict[str, Any]], list[str]] | None = None
    measure: Callable[[argparse.Namespace], Report] | None = None
    report_path: Callable[[argparse.Namespace], Path | None] | None = None
    versions: tuple[str, ...] = ()
    doc: str = ""

    def parser(self) -> argparse.ArgumentParser:
        return parser(self)

    def run(self, argv: Sequence[str] | None = None) -> str:
        """Parse ``argv``, measure, write and print the report; its text (as written, versions line included)."""
        return run(self, argv)


# ------------------------------------------------------------------------------------------------- command line
def parser(study: Study) -> argparse.ArgumentParser:
    """The shared command line of ``study``, then the study's own options."""
    ap = argparse.ArgumentParser(
        prog=f"beamloco study {study.name}",
        description=f"{study.measures}  Writes {study.writes}.",
        epilog=study.doc,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    if len(study.parts) > 1:
        default = ", ".join(study.default_parts or study.parts)
        ap.add_argument("--part", action="extend", nargs="+", choices=list(study.parts),
                        help=f"the parts to run (repeatable; default: {default})")
    if study.cycles is not None:
        ap.add_argument("--cycles", type=float, default=study.cycles,
                        help=f"{study.cycles_help} (default {study.cycles:g})")
    if study.out is not None:
        ap.add_argument("--out", default=study.out, help="where the report goes (default: %(default)s)")
    if study.arguments is not None:
        study.arguments(ap)
    return ap


def command(study: Study, argv: Sequence[str]) -> str:
    return " ".join(["beamloco study", study.name, *argv])


def run(study: Study, argv: Sequence[str] | None = None) -> str:
    """``beamloco study NAME [argv]``: measure, then write (:func:`write_report`) and print the report."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser(study).parse_args(argv)
    t0 = time.perf_counter()
    report = study.measure(args) if study.measure is not None else measure_parts(study, args)
    wall = f"Wall time {time.perf_counter() - t0:.0f} s (`{command(study, argv)}`)."
    text = "\n".join(report.lines).rstrip() + f"\n\n{wall}"
    path = study.report_path(args) if study.report_path is not None else (
        Path(args.out) if study.out is not None else None)
    if path is None:
        print(text)
        return text
    write_report(path, text, report.data, versions=study.versions)
    progress(f"-> {path}")
    return path.read_text()


def chosen_parts(study: Study, args: argparse.Namespace) -> list[str]:
    """The parts ``--part`` names, each once, in its order (default: the study's default parts)."""
    return list(dict.fromkeys(getattr(args, "part", None) or study.default_parts or study.parts))


def measure_parts(study: Study, args: argparse.Namespace) -> Report:
    """The title, then each chosen part's tables (its records under its name in the data), then the reading."""
    lines = list(study.title(args)) if study.title is not None else []
    data: dict[str, Any] = {}
    for name in chosen_parts(study, args):
        tables = study.parts[name](args)
        records: list[Any] = []
        for table in [tables] if isinstance(tables, Table) else tables:
            table_lines, table_records = tabulate(table, f"{study.name} {name}" if len(study.parts) > 1
                                                  else study.name)
            lines += [*table_lines, ""]
            records += table_records
        data[name] = records
    if study.reading is not None:
        lines += study.reading(args, data)
    return Report(lines, data)


def tabulate(table: Table, what: str) -> tuple[list[str], list[Any]]:
    """Run every case of ``table`` (each reported on stderr as it ends); its lines and its records."""
    lines, done = list(table.head), []
    cases = list(table.cases)
    for k, case in enumerate(cases):
        t0 = time.perf_counter()
        result = table.run(case)
        done.append((case, result))
        row = table.row(case, result)
        lines += [row] if isinstance(row, str) else list(row)
        progress(f"[{what} {k + 1}/{len(cases)}] {case_label(case)} ({time.perf_counter() - t0:.1f} s)")
    lines += table.tail(done) if callable(table.tail) else list(table.tail)
    record = table.record or default_record
    return lines, [record(case, result) for case, result in done]


def case_label(case: Any) -> str:
    """A case's name in the progress lines: its ``label`` where it has one."""
    label = getattr(case, "label", None)
    return label if isinstance(label, str) else str(case)


def default_record(case: Any, result: Any) -> Any:
    """``{"case": label, "settings": overrides, **result}`` (a result that is no dict: under ``"value"``)."""
    head = {"case": case.label, "settings": case.settings} if isinstance(case, Case) else {"case": case}
    return {**head, **(result if isinstance(result, dict) else {"value": result})}


def progress(message: str) -> None:
    """One line of progress on stderr (the report itself goes to stdout)."""
    print(message, file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------------------------------- measuring
def paper_run(mode: str, cycles: float, **overrides: Any) -> dict[str, Any]:
    """The steady figures of one paper-gait run (:func:`~beamloco.envs.runner.run_paper_gait`), the first
    ``settle_cycles`` discarded: ``eta`` (signed displacement per cycle / L, + = toward +x), ``flip`` and ``roll``
    (rotation about the lateral / the body axis per cycle run, rad), ``forward`` and ``lateral`` (m per cycle along
    and across the mean heading), ``ratio`` (|lateral| / |forward|), ``climb`` (m per cycle), ``rise`` (m over the
    run), ``max_height`` (m), ``rt`` (real-time factor) and the physics ``warnings``."""
    r = run_paper_gait(mode, cycles=cycles, **overrides)
    m, spec = r.metrics, r.spec
    steady = max(m["steady_cycles"], 1e-12)  # settling shortened in a run shorter than it plus one cycle
    return dict(
        eta=m["displacement"] / steady / spec.length,
        flip=m["flip"] / m["cycles"],
        roll=m["axial_roll"] / m["cycles"],
        forward=m["speed_heading"] * spec.period,
        lateral=m["lateral_speed"] * spec.period,
        ratio=m["lateral_to_forward"],
        climb=m["climb"],
        rise=m["rise"],
        max_height=m["max_height"],
        rt=r.real_time_factor,
        warnings=r.warnings,
    )


def checks_run(name: str, overrides: dict[str, Any], seed: int) -> dict[str, Any]:
    """One paper-gait run of the main table's length (the mode's ``episode_cycles``) from ``seed``: every check's
    quantity and verdict, the headline metric, the real-time factor, wall seconds and warnings."""
    spec = MODES[name]
    t0 = time.perf_counter()
    res = run_paper_gait(name, cycles=spec.episode_cycles, seed=seed, **overrides)
    metric = bench_mode(name).metric
    return {
        "mode": name, "overrides": overrides, "seed": seed,
        "headline": metric, "value": res.metrics.get(metric),
        "checks": [{"quantity": c.quantity, "value": c.measure(res.metrics),
                    "verdict": c.verdict(c.measure(res.metrics))} for c in spec.checks],
        "real_time_factor": res.real_time_factor, "wall_seconds": time.perf_counter() - t0,
        "warnings": res.warnings,
    }


def check_modes(study: str, modes: Sequence[str] | None) -> None:
    """``SystemExit`` naming the modes of ``--modes`` that are not registered, and the ones that are."""
    unknown = [m for m in modes or () if m not in MODES]
    if unknown:
        raise SystemExit(f"beamloco study {study}: unknown mode(s) {', '.join(unknown)}; known: {', '.join(MODES)}")


_BINOPS: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_NAMES = {"pi": math.pi, "inf": math.inf}


def _eval_number(node: ast.AST) -> float:
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        return node.value
    if isinstance(node, ast.Name) and node.id in _NAMES:
        return _NAMES[node.id]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.UAdd, ast.USub)):
        v = _eval_number(node.operand)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        return _BINOPS[type(node.op)](_eval_number(node.left), _eval_number(node.right))
    raise ValueError("not a number")


def parse_value(text: str) -> Any:
    """A ``--set`` value: ``none`` -> None, ``true``/``false`` -> bool, ``20`` -> int, ``1e7``, ``pi/2`` -> float,
    ``a,b`` -> tuple (of parsed items), anything else -> the string itself."""
    t = text.strip()
    low = t.lower()
    if low in ("none", "null"):
        return None
    if low in ("true", "yes", "on"):
        return True
    if low in ("false", "no", "off"):
        return False
    if "," in t:
        return tuple(parse_value(p) for p in t.split(",") if p.strip())
    try:
        return int(t)
    except ValueError:
        pass
    try:
        value = _eval_number(ast.parse(t, mode="eval").body)
    except (SyntaxError, ValueError, ZeroDivisionError, OverflowError, TypeError):
        return t
    return int(value) if isinstance(value, int) else float(value)


class BadItem(ValueError):
    """A ``--set`` item that is not KEY=VALUE (``item``: the item as given)."""

    def __init__(self, item: str) -> None:
        super().__init__(item)
        self.item = item


def parse_items(items: Sequence[str] | None) -> dict[str, Any]:
    """``--set`` items, ``["timestep=0.001", "solver=CG"]`` -> ``{"timestep": 0.001, "solver": "CG"}`` (values by
    :func:`parse_value`; later keys win), or :class:`BadItem` for an item that is not KEY=VALUE.  The spec checks
    the values when the env is built.  The one parser of ``beamloco run / reproduce --set``, the studies' and the
    scripts'."""
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key.isidentifier():
            raise BadItem(item)
        out[key] = parse_value(value)
    return out


def parse_set(prog: str, items: Sequence[str] | None) -> dict[str, Any]:
    """:func:`parse_items` for a study or script ``prog`` (the command): ``SystemExit`` naming a bad item."""
    try:
        return parse_items(items)
    except BadItem as err:
        raise SystemExit(f"{prog}: --set {err.item!r}: write KEY=VALUE") from None


def machine() -> dict[str, Any]:
    """Where a timing ran: CPU count, processor, Python, the versions record and the date."""
    import mujoco

    return {
        "cpus": os.cpu_count(),
        "processor": platform.processor() or platform.machine(),
        "python": platform.python_version(),
        "mujoco": mujoco.__version__,
        "versions": versions_record(),
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }


# ---------------------------------------------------------------------------------------------------- formatting
def fmt(x: Any, spec: str = "+.4f", missing: str = "n/a") -> str:
    """``x`` formatted by ``spec``; ``missing`` for None or NaN (an infinity prints as ``inf``)."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return missing
    return format(x, spec)


def pct(x: float | None) -> str:
    """A fraction as a percentage with one decimal (``-`` when missing)."""
    return "-" if x is None or not math.isfinite(x) else f"{100 * x:.1f} %"


def warned(warnings: Sequence[str]) -> str:
    """`` [warnings]`` after a row that ran with physics warnings, else nothing."""
    return f" {list(warnings)}" if warnings else ""


def json_default(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def clean(obj: Any) -> Any:
    """NaN/inf -> None so the JSON is standard."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    return obj


def write_report(path: Path | str, text: str, data: Any = None, echo: bool = True,
                 versions: Sequence[str] = ()) -> Path:
    """A study's Markdown report: written to ``path`` (folders made) with a last line naming the versions it ran
    under (:mod:`beamloco.versions`; ``versions``: distributions named besides the core), ``data`` as JSON beside it
    (same name, ``.json``, with a ``versions`` entry) when given, and the text printed unless ``echo`` is False."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    record = versions_record(*versions)
    text = f"{text.rstrip()}\n\nVersions: {versions_line(record)}.\n"
    path.write_text(text)
    if data is not None:
        data = {**data, "versions": record} if isinstance(data, dict) else {"versions": record, "data": data}
        path.with_suffix(".json").write_text(json.dumps(data, indent=1, default=json_default))
    if echo:
        print(text)
    return path
