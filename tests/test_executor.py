"""Independent runs in parallel (beamloco.executor): every task's result comes back, a task that raises gives its
error, a task whose worker dies is started again and, dying every time, reported; the same on a local Ray cluster,
and the main job on Ray gives the serial run's table and videos."""

from __future__ import annotations

import json
import os
import pathlib
import sys

import pytest

from beamloco import executor, reproduce
from beamloco.envs.modes import MODES


def square(x: int) -> int:
    if x < 0:
        raise ValueError(f"negative {x}")
    return x * x


def dies_once(marker: str, x: int) -> int:
    """Kills its own process the first time it is given ``x == 1`` (module level: the workers import it)."""
    path = pathlib.Path(marker)
    if x == 1 and not path.exists():
        path.write_text("died")
        os._exit(9)
    return x


def always_dies(x: int) -> int:
    os._exit(9)


@pytest.fixture(scope="module")
def ray_cluster():
    ray = pytest.importorskip("ray", reason="the cluster extra (pip install 'beamloco[cluster]') is not installed")
    # this test module is not importable by name from Ray's workers: send its functions by value
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield ray
    ray.shutdown()


def _all(fn, tasks, **kw) -> dict:
    return dict(executor.run_tasks(fn, tasks, **kw))


@pytest.mark.parametrize("where", ["process", "ray"])
def test_every_result_comes_back_and_an_error_is_returned(where, request) -> None:
    if where == "ray":
        request.getfixturevalue("ray_cluster")
    out = _all(square, [(3,), (-1,), (4,)], jobs=2, executor=where)
    assert out[0] == 9 and out[2] == 16
    assert isinstance(out[1], ValueError) and "negative -1" in str(out[1])


@pytest.mark.parametrize("where", ["process", "ray"])
def test_a_dying_worker_is_retried_and_dying_always_is_reported(where, request, tmp_path) -> None:
    if where == "ray":
        request.getfixturevalue("ray_cluster")
    retried = []
    marker = str(tmp_path / "marker")
    out = _all(dies_once, [(marker, 0), (marker, 1)], jobs=2, executor=where, on_retry=retried.append)
    assert out == {0: 0, 1: 1} and pathlib.Path(marker).exists()  # task 1's worker died once, its second try ran
    if where == "process":
        assert retried and 1 in retried[0]  # a broken pool starts its unfinished tasks again (Ray retries alone)
    out = _all(always_dies, [(0,)], jobs=1, executor=where)
    assert isinstance(out[0], executor.WorkerDied) and "died" in str(out[0])


def test_bad_executor_and_jobs_are_refused() -> None:
    with pytest.raises(ValueError, match="executor='dask'"):
        list(executor.run_tasks(square, [(1,)], jobs=1, executor="dask"))
    with pytest.raises(ValueError, match="jobs=0"):
        list(executor.run_tasks(square, [(1,)], jobs=0))


def test_the_main_job_on_ray_gives_the_serial_outputs(ray_cluster, tmp_path) -> None:
    """Crawl and Wheel filmed on Ray workers: the videos come back through Ray, the table is the serial run's."""
    from beamloco.envs import view

    try:
        view.probe_backend()
    except view.RenderBackendError as err:  # pragma: no cover - machines without off-screen OpenGL
        pytest.skip(str(err))
    small = dict(width=96, height=64, fps=10.0, keyframes=2)
    settings = {"seed": 0, "video": True, "width": 96, "height": 64, "fps": 10.0, "playback": 1.0, "overrides": {},
                "cycles": 0.5, "seconds": None}
    specs = [MODES["Crawl"], MODES["Wheel"]]
    serial = reproduce.reproduce(specs, [0.5, 0.5], tmp_path / "serial", {}, settings, ["test"], no_progress=True,
                                 jobs=1, **small)
    on_ray = reproduce.reproduce(specs, [0.5, 0.5], tmp_path / "ray", {}, settings, ["test"], no_progress=True,
                                 jobs=2, executor="ray", **small)
    assert on_ray["settings"]["executor"] == "ray"
    for a, b in zip(serial["modes"], on_ray["modes"]):
        assert a["metrics"] == b["metrics"] and a["passed"] == b["passed"] and a["video_frames"] == b["video_frames"]
        assert (tmp_path / "serial" / a["video"]).read_bytes() == (tmp_path / "ray" / b["video"]).read_bytes()
    assert json.loads((tmp_path / "ray" / "results.json").read_text())["modes"][0]["name"] == "Crawl"


def test_a_ladder_run_in_parallel_measures_what_the_serial_one_does() -> None:
    from beamloco.studies import speed_error as se

    kw = dict(segments=(10,), timesteps=(0.0005, 0.001), variants=False, cycles=1.5, progress=False)
    serial, parallel = se.speed_error(["Crawl"], **kw), se.speed_error(["Crawl"], jobs=2, **kw)
    values = [[r["value"] for r in res["modes"]["Crawl"]["rows"]] for res in (serial, parallel)]
    assert values[0] == values[1] and len(values[0]) == 3 and parallel["jobs"] == 2


def test_cma_es_candidates_on_ray_score_as_in_local_processes(ray_cluster, tmp_path) -> None:
    pytest.importorskip("cma")
    from beamloco.studies import learning

    recs = {}
    for where in ("process", "ray"):
        learning.optimize_gait(learning.OptimizeConfig("Crawl", generations=1, popsize=2, cycles=1, workers=2,
                                                       executor=where, video=False, out=tmp_path / where))
        recs[where] = json.loads((tmp_path / where / "record.json").read_text())
    assert recs["ray"]["evaluations"] == 2 and recs["ray"]["history"] == [
        {**g, "wall_s": recs["ray"]["history"][0]["wall_s"]} for g in recs["process"]["history"]]
    assert recs["ray"]["best"]["objective"] == recs["process"]["best"]["objective"]
