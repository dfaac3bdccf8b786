"""The main job's machinery: modes in parallel processes give the serial run's outputs, a dying worker is survived,
and long work shows that it is alive (progress lines in a log, the compile of a large model)."""

from __future__ import annotations

import io
import json
import os
import pathlib
import time

import pytest

from beamloco import progress, reproduce
from beamloco.envs import view
from beamloco.envs.modes import MODES
from beamloco.report import ModeRun

SMALL = dict(width=96, height=64, fps=10.0, keyframes=2)


@pytest.fixture
def gl() -> None:
    try:
        view.probe_backend()
    except view.RenderBackendError as err:  # pragma: no cover - machines without any off-screen OpenGL
        pytest.skip(str(err))


def _run(out: pathlib.Path, jobs: int) -> dict:
    specs = [MODES["Crawl"], MODES["Wheel"]]
    settings = {"seed": 0, "video": True, "width": 96, "height": 64, "fps": 10.0, "playback": 1.0, "overrides": {},
                "cycles": 0.5, "seconds": None}
    return reproduce.reproduce(specs, [0.5, 0.5], out, {}, settings, ["test"], no_progress=True, jobs=jobs, **SMALL)


def test_parallel_modes_give_the_serial_outputs(gl, tmp_path):
    serial, parallel = _run(tmp_path / "serial", 1), _run(tmp_path / "parallel", 2)
    assert parallel["settings"]["jobs"] == 2 and serial["settings"]["jobs"] == 1
    assert [m["name"] for m in parallel["modes"]] == ["Crawl", "Wheel"]  # the given order, whatever finished first
    for a, b in zip(serial["modes"], parallel["modes"]):
        assert a["metrics"] == b["metrics"] and a["passed"] == b["passed"]
        assert a["video_frames"] == b["video_frames"] > 0 and a["render_seconds"] > 0
        assert (tmp_path / "serial" / a["video"]).read_bytes() == (tmp_path / "parallel" / b["video"]).read_bytes()
    assert (tmp_path / "serial" / "contact_sheet.png").read_bytes() == (
        tmp_path / "parallel" / "contact_sheet.png").read_bytes()
    assert json.loads((tmp_path / "parallel" / "results.json").read_text())["settings"]["jobs"] == 2
    report = (tmp_path / "parallel" / "REPORT.md").read_text()
    assert "Drawing (ms per frame)" in report


def dies_once(spec, overrides, cycles, kwargs):
    """A worker (module level, for spawned processes) that kills its process the first time it is given Wheel."""
    marker = pathlib.Path(os.environ["BEAMLOCO_TEST_MARKER"])
    if spec.name == "Wheel" and not marker.exists():
        marker.write_text("died")
        os._exit(9)
    return ModeRun(spec, overrides, cycles, error="ran")


def always_dies(spec, overrides, cycles, kwargs):
    os._exit(9)


def test_a_dying_worker_is_retried_then_reported(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("BEAMLOCO_TEST_MARKER", str(tmp_path / "marker"))
    specs = [MODES["Crawl"], MODES["Wheel"]]
    runs: dict[int, ModeRun] = {}
    args = (specs, [0.5, 0.5], {}, [None, None], {}, 2, True, [0, 1], runs.__setitem__)
    reproduce._parallel(*args, worker=dies_once)
    assert [runs[i].error for i in (0, 1)] == ["ran", "ran"]  # Wheel's worker died once, the second attempt ran
    # a broken pool fails every future not yet done: Crawl is run again too when its result had not come back
    died = [line for line in capsys.readouterr().out.splitlines() if line.startswith("a worker process died")]
    assert died in (["a worker process died: running Wheel again"],
                    ["a worker process died: running Crawl, Wheel again"]), died
    runs.clear()
    reproduce._parallel(*args, worker=always_dies)
    assert all(runs[i].error and "worker process died" in runs[i].error for i in (0, 1))
    assert not any(runs[i].passed for i in (0, 1))


def test_long_runs_print_a_line_now_and_then_where_no_bar_shows(monkeypatch, capsys):
    monkeypatch.setattr(reproduce, "LOG_EVERY", 0.0)
    run = reproduce.run_mode(MODES["Crawl"], {}, 0.2, heartbeat=True)
    assert run.result is not None
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("Crawl: ")]
    assert len(lines) >= 2 and "simulated s" in lines[-1]


def test_jobs_must_be_a_whole_number(tmp_path):
    with pytest.raises(ValueError, match="jobs=0"):
        reproduce.reproduce([MODES["Crawl"]], [0.5], tmp_path, {}, {}, [], jobs=0, video=False)


class _Log(io.StringIO):
    def isatty(self) -> bool:
        return False


def test_working_is_silent_when_quick_and_says_it_is_alive_when_not(monkeypatch):
    log = _Log()
    with progress.Working("quick", quiet=5.0, stream=log):
        pass
    assert log.getvalue() == ""
    monkeypatch.setattr(progress, "LOG_EVERY", 0.05)
    with progress.Working("slow", quiet=0.0, stream=log) as w:
        deadline = time.monotonic() + 30.0  # a loaded machine may run the watcher late: wait for its lines
        while log.getvalue().count("\n") < 2 and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(0.2)
    lines = log.getvalue().splitlines()
    assert len(lines) >= 3 and lines[0].startswith("slow ... ") and lines[-1].startswith("slow: done in ")
    assert w.seconds >= 0.2
    with pytest.raises(ValueError, match="quiet=-1"):
        progress.Working("x", quiet=-1)


def test_compiling_a_large_model_says_so(monkeypatch, capsys):
    """The env's compile is wrapped in :class:`progress.Working` (the DEM bed's takes tens of seconds)."""
    import beamloco.envs.beam_env as beam_env

    monkeypatch.setattr(beam_env, "Working", lambda what: progress.Working(what, quiet=0.0))
    beam_env.BeamEnv("Crawl").close()
    err = capsys.readouterr().err
    assert "beamloco: compiling Crawl's model (" in err and ": done in " in err


def test_resume_keeps_the_finished_modes_and_runs_the_rest(gl, tmp_path, monkeypatch):
    """A run that stopped after Crawl resumes: Crawl is taken from ``out/modes`` (not run again: the runner is
    replaced by one that fails it), Wheel runs, and the outputs are those of one uninterrupted run."""
    whole = _run(tmp_path / "whole", 1)
    out = tmp_path / "resumed"
    settings = {"seed": 0, "video": True, "width": 96, "height": 64, "fps": 10.0, "playback": 1.0, "overrides": {},
                "cycles": 0.5, "seconds": None}
    reproduce.reproduce([MODES["Crawl"]], [0.5], out, {}, settings, ["test"], no_progress=True, **SMALL)
    assert (out / "modes" / "Crawl.json").exists() and (out / "modes" / "Crawl.keyframes.npz").exists()
    crawl_video = (out / "Crawl.mp4").stat().st_mtime_ns
    real = reproduce.run_paper_gait

    def only_wheel(name, **kw):
        assert name != "Crawl", "Crawl was run again"
        return real(name, **kw)

    monkeypatch.setattr(reproduce, "run_paper_gait", only_wheel)
    doc = reproduce.reproduce([MODES["Crawl"], MODES["Wheel"]], [0.5, 0.5], out, {}, settings, ["test"],
                              no_progress=True, jobs=1, resume=True, **SMALL)
    assert doc["settings"]["resumed"] == 1 and (out / "Crawl.mp4").stat().st_mtime_ns == crawl_video
    for a, b in zip(whole["modes"], doc["modes"]):
        assert a["metrics"] == b["metrics"] and a["passed"] == b["passed"] and a["checks"] == b["checks"]
        assert a["keyframe_times"] == b["keyframe_times"]
    assert (tmp_path / "whole" / "contact_sheet.png").read_bytes() == (out / "contact_sheet.png").read_bytes()
    # another setting, or other code, is another run: nothing is kept
    monkeypatch.setattr(reproduce, "run_paper_gait", real)
    doc = reproduce.reproduce([MODES["Crawl"]], [0.5], out, {}, settings, ["test"], no_progress=True, resume=True,
                              seed=1, **SMALL)
    assert doc["settings"]["resumed"] == 0
    monkeypatch.setattr(reproduce, "code_digest", lambda: "other code")
    doc = reproduce.reproduce([MODES["Crawl"]], [0.5], out, {}, settings, ["test"], no_progress=True, resume=True,
                              seed=1, **SMALL)
    assert doc["settings"]["resumed"] == 0


def test_a_killed_reproduce_resumes_where_it_stopped(tmp_path):
    """Kill the driver once the first mode is kept, then ``--resume``: the kept mode is not run again."""
    import signal
    import subprocess
    import sys

    out = tmp_path / "out"
    argv = [sys.executable, "-m", "beamloco", "reproduce", "--modes", "Crawl", "Wheel", "--seconds", "2",
            "--no-video", "--jobs", "1", "--no-progress", "--out", str(out)]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + 120
    while not (out / "modes" / "Crawl.json").exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert (out / "modes" / "Crawl.json").exists() and not (out / "results.json").exists()
    done = subprocess.run([*argv, "--resume"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "Crawl" in done.stdout and "kept from an earlier run" in done.stdout
    assert "1 mode kept from an earlier run" in done.stdout
    doc = json.loads((out / "results.json").read_text())
    assert [m["name"] for m in doc["modes"]] == ["Crawl", "Wheel"] and doc["passed"]
