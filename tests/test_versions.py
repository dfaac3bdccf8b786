"""The lock and the versions every result names (``beamloco.versions``, ``requirements/``)."""

from __future__ import annotations

import json
import pathlib
import tomllib

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

from beamloco import versions

ROOT = pathlib.Path(__file__).resolve().parents[1]
REQ = ROOT / "requirements"
LOCK, LOCK_RL, PINS = REQ / "lock.txt", REQ / "lock-rl.txt", REQ / "pins.txt"


def _pyproject_requirements(*extras: str) -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = list(project["dependencies"])
    for extra in extras:
        reqs += project["optional-dependencies"][extra]
    return [Requirement(r) for r in reqs]


@pytest.mark.parametrize("lock, extras", [(LOCK, ("test", "plot", "dm", "docs")),
                                          (LOCK_RL, ("test", "plot", "dm", "docs", "rl"))])
def test_the_lock_pins_every_requirement_within_pyprojects_ranges(lock, extras) -> None:
    """pyproject.toml keeps compatible ranges; the lock pins one release of each, inside them."""
    pins = versions.lock_pins(lock)
    for req in _pyproject_requirements(*extras):
        name = versions._normal(req.name)
        assert name in pins, f"{req.name} (pyproject.toml) is not in {lock.name}: run make lock"
        assert req.specifier.contains(Version(pins[name]), prereleases=True), (req, pins[name])


def test_the_learning_lock_extends_the_main_lock_and_keeps_the_pins() -> None:
    main, rl, pins = versions.lock_pins(LOCK), versions.lock_pins(LOCK_RL), versions.lock_pins(PINS)
    assert {k: rl[k] for k in main} == main, "lock-rl.txt must pin what lock.txt pins, at the same releases"
    warp = versions.lock_pins(LOCK_RL.parent / "lock-warp.txt")
    assert {k: warp[k] for k in rl if k in warp} == {k: rl[k] for k in rl if k in warp}, "lock-warp extends lock-rl"
    kept = {**rl, **warp}  # each pin in the lock that installs it: MuJoCo Warp's in the warp extra's
    assert pins and all(kept[k] == v for k, v in pins.items()), (pins, {k: kept.get(k) for k in pins})
    assert pins["mujoco"] == main["mujoco"] and pins["torch"].endswith("+cpu")
    assert pins["mujoco-warp"] == pins["mujoco"], "MuJoCo Warp at MuJoCo's own release"


def test_make_installs_the_lock_and_ci_runs_readmes_test_command() -> None:
    make = (ROOT / "Makefile").read_text()
    assert "pip install -q -r $(LOCK)" in make and "pip install -q -r $(LOCK_RL)" in make
    assert "pip install -q --no-deps -e ." in make, "beamloco itself must not re-resolve the locked packages"
    assert "versions --check $(LOCK)" in make
    ci = (ROOT / ".ci" / "run").read_text()
    assert "make rl" in ci and "make test" in ci
    assert "make test" in (ROOT / "README.md").read_text()


def test_versions_are_read_at_run_time() -> None:
    import gymnasium
    import mujoco
    import numpy

    import beamloco

    v = versions.versions("dm-control", "no-such-distribution-xyz")
    assert v["mujoco"] == mujoco.__version__ and v["gymnasium"] == gymnasium.__version__
    assert v["numpy"] == numpy.__version__ and v["beamloco"] == beamloco.__version__
    assert v["no-such-distribution-xyz"] == "not installed"
    assert v["python"].count(".") == 2 and v["platform"]
    line = versions.versions_line(versions.versions_record())
    assert f"MuJoCo {mujoco.__version__}" in line and line.endswith(")")


def test_lock_differences_name_each_package_off_the_lock(tmp_path) -> None:
    lock = tmp_path / "lock.txt"
    lock.write_text("# a comment\nmujoco==4.1.0\n    # via x\nnumpy==2.0.0 ; python_version >= '3.11'\n")
    assert versions.lock_pins(lock) == {"mujoco": "4.1.0", "numpy": "2.0.0"}
    found = {"mujoco": "4.2.0", "numpy": "2.0.0", "python": "3.11.7"}
    assert versions.lock_differences(found, lock) == {"mujoco": ("4.2.0", "4.1.0")}
    assert versions.lock_differences(found, tmp_path / "absent.txt") is None


def test_check_exits_one_naming_what_is_off_the_lock(tmp_path, capsys) -> None:
    import mujoco

    lock = tmp_path / "lock.txt"
    lock.write_text(f"mujoco=={mujoco.__version__}\n")
    assert versions.main(["--check", str(lock)]) == 0
    lock.write_text("mujoco==0.0.1\n")
    assert versions.main(["--check", str(lock)]) == 1
    assert f"mujoco: installed {mujoco.__version__}, lock 0.0.1" in capsys.readouterr().out


def test_reports_name_their_versions(tmp_path) -> None:
    """A study report (studies.harness.write_report) ends with its versions; its JSON carries them."""
    import mujoco

    from beamloco.studies.harness import write_report

    path = write_report(tmp_path / "r.md", "# A study\n\n| a |\n|---|\n| 1 |", [{"a": 1}], echo=False)
    assert f"MuJoCo {mujoco.__version__}" in path.read_text().splitlines()[-1]
    data = json.loads(path.with_suffix(".json").read_text())
    assert data["data"] == [{"a": 1}] and data["versions"]["mujoco"] == mujoco.__version__
