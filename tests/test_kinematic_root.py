"""The beam's kinematic root (``ModeSpec.kinematic_root``): the same beam whichever segment carries the free joint,
and why the simulations still differ -- MuJoCo's contact solve leaves out the tree-dependent term J'v."""

from __future__ import annotations

import importlib.util
import json
import pathlib

import mujoco
import numpy as np
import pytest

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.model import build_model, root_segment
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.modes.spec import bench_mode
from beamloco.envs.runner import run_paper_gait
from beamloco.report import headline_settings
from beamloco.studies import get


MIDDLE_ROOTED = {"Squirm", "SquirmCrevice"}
"""The modes rooted in the middle by default: every check's quantity where the tail-rooted beam put it, faster
(docs/benchmarks.md, "The kinematic root")."""


def test_every_other_mode_is_rooted_at_its_tail() -> None:
    """The tail (segment 0) carries the free joint but where the middle was measured to keep every figure."""
    for name, spec in MODES.items():
        middle = name in MIDDLE_ROOTED
        assert spec.kinematic_root == ("middle" if middle else "tail"), name
        assert root_segment(spec) == (spec.n_segments // 2 if middle else 0)
        assert ("kinematic root = middle" in headline_settings(spec)) == middle  # REPORT.md's settings line says so


@pytest.mark.parametrize("name", ["Crawl", "Slither", "CurvedTurn", "SledTurnLoad", "Swim", "HelixRoll", "Creep",
                                  "SlitherTurn", "Squirm", "PillarClimb", "WireRoll"])
def test_middle_root_builds_the_same_beam(name: str) -> None:
    """Rooted in the middle (feet, a pre-curved arc, a sled's second beam, water, a helix, axial slides, a coil round
    a pillar or a wire: placed from its tail segment's pose, whichever segment is the root), the beam starts in the
    same place, and the free joint sits on segment N // 2."""
    envs = [BeamEnv(name, kinematic_root=root, reset_noise_scale=0.0) for root in ("tail", "middle")]
    for env in envs:
        env.reset(seed=0)
    tail, mid = envs
    np.testing.assert_allclose(mid.data.xpos[mid.all_segment_bodies], tail.data.xpos[tail.all_segment_bodies],
                               atol=1e-12)
    np.testing.assert_allclose(mid.data.xmat[mid.all_segment_bodies], tail.data.xmat[tail.all_segment_bodies],
                               atol=1e-12)
    m = mid.model
    root = m.joint("root")
    assert m.body(m.jnt_bodyid[root.id]).name == f"seg{mid.mode.n_segments // 2}"
    assert m.nv == tail.model.nv


@pytest.mark.parametrize("name, why", [("RingWheel", "a ring"), ("WallClimb", "init_tilt=1.5708")])
def test_middle_root_is_refused_where_it_is_not_built(name: str, why: str) -> None:
    with pytest.raises(ValueError, match=rf"kinematic_root='middle'.*{why}"):
        make_spec(name, kinematic_root="middle")
    with pytest.raises(ValueError, match="kinematic_root='head'"):
        make_spec(name, kinematic_root="head")


def _matched_pair(n: int = 8, seed: int = 0, contact: bool = True, mode: str = "Creep"):
    """``mode``'s beam of ``n`` segments rooted at its tail and in its middle, put in the same physical state (random
    bends and rates, pressed 3 mm into the floor so that every contact is well inside it) and run through
    ``mj_forward``."""
    pair = []
    for root in ("tail", "middle"):
        mj, _, _ = build_model(make_spec(mode, n_segments=n, kinematic_root=root, integrator="implicitfast"))
        m = mj.compile()
        if not contact:
            m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        pair.append((m, mujoco.MjData(m)))
    (ma, da), (mb, db) = pair
    rng = np.random.default_rng(seed)
    hinges = [ma.joint(j).name for j in range(ma.njnt) if ma.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE]
    q, v = rng.normal(0.0, 0.05, len(hinges)), rng.normal(0.0, 2.0, len(hinges))
    for m, d in pair:
        for name, qk, vk in zip(hinges, q, v):
            j = m.joint(name).id
            d.qpos[m.jnt_qposadr[j]], d.qvel[m.jnt_dofadr[j]] = qk, vk
        d.act[:] = rng.normal(0.0, 5.0, m.nu) if m is ma else da.act
    da.qpos[2] -= 0.003
    da.qvel[:6] = rng.normal(0.0, 0.5, 6)
    mujoco.mj_forward(ma, da)
    mid = ma.body(f"seg{n // 2}").id  # the middle tree's root body, seen in the tail tree
    db.qpos[:3], db.qpos[3:7] = da.xpos[mid], da.xquat[mid]
    vel = np.zeros(6)
    mujoco.mj_objectVelocity(ma, da, mujoco.mjtObj.mjOBJ_BODY, mid, vel, 0)  # world frame: angular, linear
    db.qvel[:3], db.qvel[3:6] = vel[3:], da.xmat[mid].reshape(3, 3).T @ vel[:3]
    mujoco.mj_forward(mb, db)
    return pair


def _body_accelerations(m, d, n: int) -> np.ndarray:
    mujoco.mj_rnePostConstraint(m, d)
    out = np.zeros((n, 6))
    for i in range(n):
        mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_BODY, m.body(f"seg{i}").id, out[i], 0)
    return out


def _contact_rows(m, d) -> dict:
    """Per contact (its segment and point): the solver's unconstrained contact acceleration J a0, in the contact
    frame, and the term it leaves out, J'v (``mj_jacDot`` at the contact point)."""
    J = np.zeros((d.nefc, m.nv))
    mujoco.mju_sparse2dense(J, d.efc_J, d.efc_J_rownnz, d.efc_J_rowadr, d.efc_J_colind)
    jac, rows = np.zeros((3, m.nv)), {}
    for c in d.contact[:d.ncon]:
        assert c.efc_address >= 0 and c.dim == 3
        jdv = np.zeros(3)
        for body, sign in ((m.geom_bodyid[c.geom2], 1.0), (m.geom_bodyid[c.geom1], -1.0)):
            if body:
                mujoco.mj_jacDot(m, d, jac, None, c.pos, body)
                jdv += sign * jac @ d.qvel
        seg = m.body(m.geom_bodyid[c.geom2] or m.geom_bodyid[c.geom1]).name
        a = slice(c.efc_address, c.efc_address + 3)
        rows[(seg, *np.round(c.pos, 7))] = (J[a] @ d.qacc_smooth, c.frame.reshape(3, 3) @ jdv, d.efc_R[a].copy(),
                                              d.efc_aref[a].copy())
    return rows


@pytest.mark.parametrize("mode", ["Creep", "SlitherTurn"])
def test_the_two_trees_are_the_same_mechanics(mode: str) -> None:
    """Without contacts, the same state gives the same accelerations of every segment whichever tree holds it (pitch
    hinges; yaw hinges, axial slides and edge feet)."""
    (ma, da), (mb, db) = _matched_pair(contact=False, mode=mode)
    acc_a, acc_b = _body_accelerations(ma, da, 8), _body_accelerations(mb, db, 8)
    np.testing.assert_allclose(acc_b, acc_a, atol=1e-9 * np.abs(acc_a).max())


def test_the_contact_solve_differs_by_the_omitted_jdot_v_term() -> None:
    """With contacts, the two trees give the solver the same regularisation and reference acceleration per contact
    row, but unconstrained contact accelerations J a0 that differ -- by exactly the difference of the term MuJoCo
    leaves out: J a0 + J'v (the contact point's true unconstrained acceleration) agrees to round-off.  So the
    contact forces, and the trajectories, depend on the tree."""
    (ma, da), (mb, db) = _matched_pair()
    ra, rb = _contact_rows(ma, da), _contact_rows(mb, db)
    assert ra.keys() == rb.keys() and len(ra) >= 16
    keys = sorted(ra)
    a0 = np.array([ra[k][0] for k in keys]), np.array([rb[k][0] for k in keys])
    true = np.array([ra[k][0] + ra[k][1] for k in keys]), np.array([rb[k][0] + rb[k][1] for k in keys])
    scale = np.abs(a0[0]).max()
    for i in (2, 3):  # R and aref: the same per row
        np.testing.assert_allclose(np.array([rb[k][i] for k in keys]), np.array([ra[k][i] for k in keys]),
                                   rtol=1e-9, atol=1e-9)
    assert np.abs(a0[1] - a0[0]).max() > 1e-4 * scale  # the solver sees different contact accelerations ...
    np.testing.assert_allclose(true[1], true[0], atol=1e-10 * scale)  # ... whose true values agree
    f_a = _body_accelerations(ma, da, 8)
    assert np.abs(_body_accelerations(mb, db, 8) - f_a).max() > 1e-6 * np.abs(f_a).max()


def test_middle_root_is_measured_by_its_study(tmp_path) -> None:
    """``beamloco study kinematic-root`` runs both trees of a mode; the tail's value is the main table's."""
    out = tmp_path / "root.md"
    text = get("kinematic-root").run(["--modes", "Hop,RingWheel", "--jobs", "1", "--out", str(out)])
    data = json.loads(out.with_suffix(".json").read_text())
    hop = next(r for r in data["roots"] if r["mode"] == "Hop")
    assert hop["tail"]["value"] == run_paper_gait("Hop", cycles=MODES["Hop"].episode_cycles).metrics[bench_mode("Hop").metric]
    assert hop["middle"]["value"] > 0.0 and hop["middle"]["real_time_factor"] > 0.0
    assert "| RingWheel |" in text and "not built (a ring)" in text


def test_putting_jdot_back_closes_crawls_tree_gap() -> None:
    """``scripts/jdot_correction.py``: with every contact row's J'v put back, Crawl's two trees crawl the same
    distance over two periods to a tenth of the gap MuJoCo's own step leaves between them (docs/benchmarks.md), at
    Crawl's former 2 ms step and 4 ms contact, where implicitfast's own step error is small beside the gap (at its
    1 ms step and 2 ms contact it is not: the corrected pair then agrees only as dt shrinks)."""
    former = {"timestep": 0.002, "frame_skip": 10, "contact_timeconst": 0.004}
    path = pathlib.Path(__file__).resolve().parents[1] / "scripts" / "jdot_correction.py"
    spec = importlib.util.spec_from_file_location("jdot_correction", path)
    probe = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probe)
    plain = [probe.run("Crawl", root, False, 2.0, **former)[0] for root in ("tail", "middle")]
    fixed = [probe.run("Crawl", root, True, 2.0, **former)[0] for root in ("tail", "middle")]
    assert abs(plain[1] - plain[0]) > 0.01 * abs(plain[0])
    assert abs(fixed[1] - fixed[0]) < 0.15 * abs(plain[1] - plain[0])
    assert probe.beam_env.mujoco is mujoco  # the probe hands the real module back
