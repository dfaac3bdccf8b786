"""The versions a result was made under, read at run time, and whether they are the lock's.

Every result beamloco writes (``results.json`` and REPORT.md, the bench and study reports, the learning records)
carries :func:`versions`: the installed releases of beamloco and of what decides its numbers, the Python and the
platform.  :func:`lock_differences` compares them with the repository's lock (``requirements/lock.txt``), so a
report says whether it is the published setup or another one.

This module imports nothing of beamloco and no third-party package: it sits at the bottom of the layers.
"""

from __future__ import annotations

import importlib.metadata
import pathlib
import platform
import re

CORE = ("beamloco", "mujoco", "gymnasium", "numpy")
"""Distributions named in every result: the package and what decides its numbers."""
LEARNING = ("torch", "stable-baselines3", "cma")
"""Distributions named in learning records (besides :data:`CORE`)."""
DM = ("dm-control",)
"""Named where the dm_control interface ran."""
WARP = ("mujoco-warp", "warp-lang", "torch")
"""Named where the MuJoCo Warp backend ran (``versions(*WARP)``)."""

LOCK = pathlib.Path(__file__).resolve().parent / "requirements" / "lock-rl.txt"
"""The full lock of a repository checkout (absent from an installed wheel): every package of every extra."""

_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;#]+)")


def _normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def installed(name: str) -> str | None:
    """The installed release of distribution ``name``, or None."""
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return None


def versions(*extra: str) -> dict[str, str]:
    """``{distribution: release}`` of :data:`CORE` and ``extra`` ("not installed" where absent), then ``python``
    and ``platform`` -- what a result names as the setup it was made under."""
    out = {name: installed(name) or "not installed" for name in (*CORE, *extra)}
    out["python"] = platform.python_version()
    out["platform"] = f"{platform.system()} {platform.machine()}"
    return out


def lock_pins(path: pathlib.Path | str = LOCK) -> dict[str, str]:
    """``{normalised name: release}`` of the ``name==release`` lines of a lock file ({} if there is none)."""
    path = pathlib.Path(path)
    if not path.exists():
        return {}
    pins = {}
    for line in path.read_text().splitlines():
        m = _PIN.match(line.strip())
        if m:
            pins[_normal(m.group(1))] = m.group(2)
    return pins


def lock_differences(found: dict[str, str], path: pathlib.Path | str = LOCK) -> dict[str, tuple[str, str]] | None:
    """``{name: (installed, locked)}`` for every distribution of ``found`` whose release is not the lock's; None
    when there is no lock to compare with (an installed wheel)."""
    pins = lock_pins(path)
    if not pins:
        return None
    out = {}
    for name, release in found.items():
        locked = pins.get(_normal(name))
        if locked is not None and release != locked:
            out[name] = (release, locked)
    return out


def versions_record(*extra: str) -> dict:
    """:func:`versions` plus ``lock``: "locked", "not locked: mujoco 4.2.0 (lock 4.1.0), ..." or "no lock here"."""
    found = versions(*extra)
    return {**found, "lock": lock_summary(found)}


def lock_summary(found: dict[str, str]) -> str:
    diff = lock_differences(found)
    if diff is None:
        return "no lock here"
    if not diff:
        return "locked"
    return "not locked: " + ", ".join(f"{n} {have} (lock {want})" for n, (have, want) in diff.items())


_LABELS = {"beamloco": "beamloco", "mujoco": "MuJoCo", "gymnasium": "Gymnasium", "numpy": "NumPy",
           "dm-control": "dm_control", "torch": "PyTorch", "stable-baselines3": "Stable-Baselines3", "cma": "cma",
           "mujoco-warp": "MuJoCo Warp", "warp-lang": "Warp", "python": "Python"}


def versions_line(record: dict[str, str]) -> str:
    """One line for a report header: ``beamloco 0.1.0, MuJoCo 4.1.0, ..., Python 3.11.7, Linux x86_64 (locked)``."""
    parts = [f"{_LABELS.get(k, k)} {v}" for k, v in record.items() if k not in ("platform", "lock")]
    line = ", ".join(parts + [record.get("platform", "")]).rstrip(", ")
    return f"{line} ({record['lock']})" if "lock" in record else line


def check(lock: pathlib.Path | str = LOCK) -> list[str]:
    """Every distribution pinned in ``lock`` whose installed release differs (or is missing): one line each."""
    out = []
    for name, want in lock_pins(lock).items():
        have = installed(name)
        if have != want:
            out.append(f"{name}: installed {have or 'nothing'}, lock {want}")
    return out


def main(argv: list[str] | None = None) -> int:
    """``python -m beamloco.versions [--check LOCK]``: print the versions; with ``--check``, exit 1 naming every
    package whose installed release is not the lock's (``make test`` runs it after installing)."""
    import argparse

    ap = argparse.ArgumentParser(prog="python -m beamloco.versions", description=main.__doc__.splitlines()[0])
    ap.add_argument("--check", metavar="LOCK", help="a lock file (requirements/lock.txt) to compare the install with")
    args = ap.parse_args(argv)
    if args.check:
        bad = check(args.check)
        if bad:
            print(f"this environment is not {args.check}:\n  " + "\n  ".join(bad))
            return 1
        print(f"installed exactly {args.check} ({len(lock_pins(args.check))} packages)")
    print(versions_line(versions_record(*DM, *LEARNING)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
