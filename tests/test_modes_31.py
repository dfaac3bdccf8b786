"""Section 3.1 modes (Figs 3-5): rising, jumping, hopping, turning over, turning, and the sled.

Each mode's outcome is asserted on a short run (1-3 periods) of its paper gait, as the physics gives it at the
registered defaults.  Where the model does not reach the paper's figure the test pins what it does reach, and says
so (JumpForward's eta).  Where the outcome hangs on the one value the paper does not give (the Young's modulus), the
test also runs the softer Crawl material and pins what changes (Hop, SledRollOver), with the rule that chose it.
Every run also asserts the stability conditions of impacts and self-contact: no physics warning, finite state,
penetration below 10 mm.
"""

from __future__ import annotations

import math
import warnings

import beamloco  # noqa: F401, I001  (first: registers the envs and sets MUJOCO_GL before mujoco is imported)

import gymnasium
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from beamloco.actuation import triangle
from beamloco.envs.beam import add_beam, rest_shape, second_beam
from beamloco.envs.media.ground import Ground
from beamloco.envs.options import configure_options
from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.modes import MODES, make_spec
from beamloco.envs.runner import run_paper_gait

SEC31 = [
    "Rise",
    "JumpForward",
    "JumpBackward",
    "Hop",
    "TurnOverLeft",
    "TurnOverRight",
    "CurvedTurn",
    "SledTurnLength",
    "SledTurnLoad",
    "SledRollOver",
]
H = 0.05
PENETRATION = 0.010
"""Deepest accepted ground penetration (m) in these runs: a fifth of the beam's thickness, as in the stability
suite (tests/test_stability.py); the 1 m high landings of the jumps sink 1-7 mm."""


def run(name: str, cycles: float, **over):
    """The paper gait of ``name`` for ``cycles`` periods; asserts a clean run (no warning, bounded penetration)."""
    res = run_paper_gait(name, cycles=cycles, **over)
    assert not res.warnings, res.warnings
    assert np.all(np.isfinite(res.trajectory))
    assert res.metrics["max_penetration"] < PENETRATION, res.metrics["max_penetration"]
    return res.metrics


# ------------------------------------------------------------------------------------------------ registry
@pytest.mark.parametrize("name", SEC31)
def test_registered_and_check_env(name: str) -> None:
    spec = MODES[name]
    assert spec.env_id == f"beamloco/{name}-v0" and spec.checks and spec.figure.startswith("Fig")
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*observation space (minimum|maximum) value is.*infinity")
        env = gymnasium.make(spec.env_id)
        check_env(env.unwrapped)
        env.close()


@pytest.mark.parametrize("name", SEC31)
def test_section_31_beam(name: str) -> None:
    """The paper's Sec 3.1 beam: L = 1 m, h = d = 0.05 m, mu_1 = 0.05 (tail end), mu_2 = 0.4 (1.0 for Hop)."""
    spec = MODES[name]
    assert (spec.length, spec.height, spec.width) == (1.0, 0.05, 0.05)
    assert spec.tail_friction == 0.05 and spec.friction == (1.0 if name == "Hop" else 0.4)
    assert spec.self_friction == 0.4 and spec.dofs == ("pitch",)


@pytest.mark.parametrize(
    "name, override, word",
    [
        ("CurvedTurn", dict(rest_curvature_yaw=7.0), "rest_curvature_yaw"),
        ("CurvedTurn", dict(rest_curvature_yaw=math.nan), "rest_curvature_yaw"),
        ("SledTurnLoad", dict(beam2_spacing=0.04), "beam2_spacing"),
        ("SledTurnLoad", dict(beam2_length=-0.5), "beam2_length"),
        ("SledTurnLoad", dict(link_station=1.5), "link_station"),
        ("SledTurnLoad", dict(beam2_load=20.0), "beam2_load"),
        ("SledTurnLoad", dict(rest_curvature_yaw=1.0), "rest_curvature_yaw"),
        ("SledTurnLoad", dict(contact="edges"), "contact"),
        ("JumpForward", dict(fall=0.0), "fall"),
        ("JumpForward", dict(hold=-0.1), "hold"),
        ("JumpForward", dict(hold=0.6), "exceeds one period"),
        ("Hop", dict(rise=1.5), "rise"),
        ("TurnOverLeft", dict(theta_tail=20.0), "theta_tail"),
        # a mu_1 end shorter than half a segment would hold no segment: no friction asymmetry, silently
        ("Rise", dict(end_fraction=0.025, n_segments=20), "end_fraction=0.025 covers no segment"),
        ("SledTurnLength", dict(beam2_length=0.25), "covers no segment at the second beam"),
    ],
)
def test_bad_parameters_are_refused(name: str, override: dict, word: str) -> None:
    with pytest.raises(ValueError, match=word):
        gymnasium.make(MODES[name].env_id, **override)


# ------------------------------------------------------------------------------------- the general pieces
def test_release_profile_hold() -> None:
    """``hold`` starts the release at rise + hold and keeps the beam flat after it; None keeps Fig 1's triangle."""
    t = np.array([0.25, 0.5, 0.51, 0.5125, 0.525, 0.6, 0.99])
    np.testing.assert_allclose(triangle(t, rise=0.5, fall=0.025, hold=0.0), [0.5, 1.0, 0.6, 0.5, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(triangle(t, rise=0.5, fall=0.025), [0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 0.4], atol=1e-12)
    pat = MODES["JumpForward"].pattern
    assert pat.hold == 0.0 and 1.0 / (pat.fall * MODES["JumpForward"].period) == pytest.approx(10.0)


def _chain(spec, root_index: int):
    mj = mujoco.MjSpec()
    configure_options(mj, spec)
    add_beam(mj, spec, Ground(), root_index=root_index)
    m = mj.compile()
    return m, mujoco.MjData(m)


@pytest.mark.parametrize("kappa, dofs", [(0.0, ("pitch",)), (1.5, ("pitch",)), (1.5, ("pitch", "yaw")),
                                         (0.0, ("yaw", "axial")), (1.5, ("pitch", "yaw", "axial"))])
def test_chain_is_the_same_whichever_segment_is_the_root(kappa: float, dofs: tuple) -> None:
    """The builder grows the tree from any segment (the sled's second beam is rooted at its middle): the same joint
    coordinates give the same shape, pre-curved or not, with one or two hinge DOFs per joint and an axial slide (a
    tail-ward child carries the inverse joints in reverse order, so a slide comes before the hinges there)."""
    spec = make_spec("Crawl", rest_curvature_yaw=kappa, dofs=dofs, n_segments=12)
    scale = {"axial": 0.1}  # strains of up to ~0.3, angles of up to ~1 rad
    q = {f"{d}{i}": v * scale.get(d, 1.0)
         for (d, i), v in zip([(d, i) for d in dofs for i in range(1, 12)],
                              np.random.default_rng(0).normal(0.0, 0.3, 11 * len(dofs)))}
    shapes = []
    for root in (0, 5, 11):
        m, d = _chain(spec, root)
        for name, v in q.items():
            d.qpos[m.jnt_qposadr[m.joint(name).id]] = v
        mujoco.mj_forward(m, d)
        ids = [m.body(f"seg{i}").id for i in range(12)]
        frame0 = d.xmat[ids[0]].reshape(3, 3)
        shapes.append((d.xpos[ids] - d.xpos[ids[0]]) @ frame0)
    np.testing.assert_allclose(shapes[1], shapes[0], atol=1e-12)
    np.testing.assert_allclose(shapes[2], shapes[0], atol=1e-12)


def test_precurved_beam_rest_shape() -> None:
    """CurvedTurn's beam lies as an arc of central angle kappa L, chord along +x, centred on the origin."""
    env = BeamEnv("CurvedTurn")
    env.reset(seed=0)
    spec = env.mode
    centres, angles = rest_shape(spec)
    kappa, n, ds = spec.rest_curvature_yaw, spec.n_segments, spec.segment_length
    np.testing.assert_allclose(np.diff(angles), kappa * ds)
    assert angles[-1] - angles[0] + kappa * ds == pytest.approx(kappa * spec.length)
    pos = env.data.xpos[env.segment_bodies, :2]
    np.testing.assert_allclose(pos, centres, atol=3e-3)  # reset noise 1e-3 on angles and position
    assert abs(env.heading()) < 0.01 and np.linalg.norm(env.com()[:2]) < 3e-3
    # the arc bulges toward -y (centre of curvature on +y for kappa > 0)
    assert pos[n // 2, 1] < pos[0, 1] - 0.05 and pos[n // 2, 1] < pos[-1, 1] - 0.05


def test_sled_structure_and_follower_loading() -> None:
    """SledTurnLength: a 0.5 m beam at y = -0.3 m, middles aligned, joined by one lateral hinge; the action drives
    the first beam, the second follows with the same central angle (curvature x L1 / L2)."""
    env = BeamEnv("SledTurnLength")
    env.reset(seed=0)
    m, spec = env.model, env.mode
    spec2 = second_beam(spec)
    n, n2 = spec.n_segments, spec.n_segments // 2  # the short beam keeps the segment length
    assert spec2.length == 0.5 and spec2.n_segments == n2
    link = m.joint("beam2_link")
    assert link.type == mujoco.mjtJoint.mjJNT_HINGE and np.allclose(link.axis, [0, 1, 0])
    assert m.nu == (n - 1) + (n2 - 1) and env.action_space.shape == (n - 1,)
    assert env.observation_space.shape == (2 * m.nu + 10,)
    mid1, mid2 = env.data.xpos[m.body(f"seg{n // 2}").id], env.data.xpos[m.body(f"beam2_seg{n2 // 2}").id]
    assert mid2[1] - mid1[1] == pytest.approx(-0.3, abs=3e-3) and abs(mid2[0] - mid1[0]) < 0.03
    # the whole sled is one tree: its centre of mass includes both beams
    total = float(np.sum(m.body_mass[1:]))
    assert m.body_subtreemass[env.root_body] == pytest.approx(total)
    env.step(np.full(n - 1, 0.5, dtype=np.float32))
    c1, c2 = env.data.ctrl[: n - 1], env.data.ctrl[n - 1 :]
    np.testing.assert_allclose(c2, 2.0 * c1[0], rtol=1e-12)  # uniform command, L1 / L2 = 2
    env = BeamEnv("SledRollOver")
    env.reset(seed=0)
    n = env.mode.n_segments
    env.step(np.full(n - 1, 0.5, dtype=np.float32))
    assert np.all(env.data.ctrl[n - 1 :] == 0.0)  # beam2_load = 0: the lower beam is passive


# ------------------------------------------------------------------------------------------ Fig 3: rising
def test_rise_head_lifts_and_eta_above_half() -> None:
    """Fig 3a-c: the head rises well off the ground and the beam moves over half a body length per cycle."""
    m = run("Rise", 2.0)  # cycle 2 measured (settle_cycles = 1)
    assert m["efficiency"] > 0.5 and m["displacement"] > 0.5
    assert m["max_head_height"] > 3 * H  # head centre line > 15 cm up (rests at h/2)
    assert abs(m["flip"]) < 0.1  # rises, does not turn over


# ----------------------------------------------------------------------------------------- Fig 3: jumping
def test_jump_forward_leaves_ground_lands_forward() -> None:
    """Fig 3d-e.  Measured eta ~ 0.3 (cycle 2) against the paper's ~2: the push-off is on the curled tail's
    mu_1 = 0.05 end, so the ground force is almost vertical (take-off vx / vz < 0.1) -- a high jump, not a long
    one.  The test pins the physics: airborne for almost half a second, forward, eta well below 1."""
    m = run("JumpForward", 2.0)
    assert m["airborne_time"] > 0.3 and m["max_clearance"] > 0.3
    assert m["displacement"] > 0.0 and m["takeoff_vz"] > 1.0 and m["takeoff_vx"] > 0.0
    assert 0.2 < m["efficiency"] < 0.6  # paper: ~2 (gap reported in the spec notes)
    assert abs(m["flip"]) < 0.2  # theta_R = pi / 2 keeps it from flipping, as the paper says


def test_jump_backward_lands_backward() -> None:
    """Fig 3f-g: the mirrored loading jumps backward although mu_1 < mu_2: the first jump, from rest, flies back over
    a body length and lands upside down (half a somersault); the upside-down beam then keeps moving back."""
    m = run("JumpBackward", 1.0, settle_cycles=0.0)
    assert m["airborne_time"] > 0.3 and m["max_clearance"] > 0.5
    assert m["displacement"] < -1.0 and m["takeoff_vx"] < -1.0 and m["takeoff_vz"] > 3.0
    assert m["flip"] == pytest.approx(math.pi, abs=0.3)
    assert MODES["JumpBackward"].episode_cycles == 1.0  # one jump per episode, as the turn-overs
    m = run("JumpBackward", 2.0, settle_cycles=1.0)  # cycle 2: the upside-down beam creeps on backward
    assert m["displacement"] < 0.0


def test_hop_quick_bend_gives_forward_and_upward_speed() -> None:
    """Fig 3h-i.  The quick bend gives the centre of mass forward and upward speed and the beam leaves the ground,
    landing forward, with no more lift than the elastic energy of the bend pays for.  On the softer Crawl material
    (E = 1e7 Pa) it does not leave the ground, and the energy budget says it cannot: why Sec 3.1 runs at 5e7 Pa."""
    assert MODES["Hop"].young == 5e7
    m = run("Hop", 1.0, settle_cycles=0.0)
    assert m["airborne_time"] > 0.1 and m["max_clearance"] > 0.05
    assert m["takeoff_vx"] > 0.3 and m["takeoff_vz"] > 0.8 and m["displacement"] > 0.1
    surplus, weight = hop_energy_surplus(MODES["Hop"])
    assert m["max_clearance"] < surplus / weight  # no more lift than the elastic energy pays for
    m = run("Hop", 1.0, settle_cycles=0.0, young=1e7)
    assert m["max_rise_speed"] > 0.3 and m["forward_speed_at_max_rise"] > 0.05
    assert m["airborne_time"] == 0.0
    # the quick bend stores U = E I kappa0^2 L / 2 and the arch alone costs m g dz
    surplus, weight = hop_energy_surplus(make_spec("Hop", young=1e7))
    assert surplus / weight < 0.025  # at most ~2 cm of centre-of-mass flight at E = 1e7 Pa, before any damping


def hop_energy_surplus(spec) -> tuple[float, float]:
    """(U - m g dz, m g): the elastic energy a quick bend from flat stores, E I kappa0^2 L / 2 (J), less the
    potential energy of the commanded arc's centre of mass above its chord, and the beam's weight (N)."""
    pat = spec.pattern
    assert pat.theta_tail == pat.theta_head  # one arc
    inertia = spec.width * spec.height**3 / 12.0
    kappa0 = pat.theta_tail / (0.5 * spec.length)
    elastic = 0.5 * spec.young * inertia * kappa0**2 * spec.length
    half = pat.theta_tail  # half the arc's central angle
    dz = spec.length / (2 * half) * (math.sin(half) / half - math.cos(half))
    weight = spec.density * spec.width * spec.height * spec.length * 9.81
    return elastic - weight * dz, weight


# ------------------------------------------------------------------------------------- Fig 4: turning over
@pytest.mark.parametrize("name, sign", [("TurnOverLeft", -1.0), ("TurnOverRight", 1.0)])
def test_turn_over(name: str, sign: float) -> None:
    """Fig 4: the body turns over once, about its lateral axis, toward the tail (left) or the head (right)."""
    m = run(name, 1.0)
    assert m["flip"] == pytest.approx(sign * math.pi, abs=0.3)
    # the head now points the other way (wrapped: the tail-to-head axis passes through the vertical during the flip,
    # so the unwrapped heading may count an extra turn)
    wrapped = (m["heading_change"] + math.pi) % (2 * math.pi) - math.pi
    assert abs(abs(wrapped) - math.pi) < 0.3
    assert abs(m["roll"]) < 0.1


# ----------------------------------------------------------------------------------------- Fig 5: turning
@pytest.fixture(scope="module")
def curved() -> dict:
    return run("CurvedTurn", 3.0)


def test_curved_beam_turns(curved: dict) -> None:
    """Fig 5a-b: the pre-curved beam turns clockwise (toward the convex side of its counter-clockwise arc), a few
    degrees per cycle: 90 deg in ~20 cycles; the mirrored arc turns the other way at the same rate."""
    rate = math.degrees(curved["turn_rate"])
    assert -7.5 < rate < -2.0
    mirrored = run("CurvedTurn", 3.0, rest_curvature_yaw=-MODES["CurvedTurn"].rest_curvature_yaw)
    assert math.degrees(mirrored["turn_rate"]) == pytest.approx(-rate, rel=0.1)
    straight = run("CurvedTurn", 2.0, rest_curvature_yaw=0.0)
    assert abs(math.degrees(straight["turn_rate"])) < 0.1


@pytest.mark.parametrize("name", ["SledTurnLength", "SledTurnLoad"])
def test_sled_turns_faster_than_curved_beam(name: str, curved: dict) -> None:
    """Fig 5c-f: the sled turns toward its slower beam, faster per cycle than the curved beam.  In space the
    long/short sled also turns tighter; the differently loaded sled turns on a slightly wider circle than the
    curved beam (~0.6 m vs ~0.5 m) -- reported, the paper says it is tighter."""
    m = run(name, 3.0)
    assert m["heading_change"] < 0.0
    assert m["turn_rate"] < 1.2 * curved["turn_rate"]  # at least 20 % faster
    if name == "SledTurnLength":
        assert m["turn_radius"] < curved["turn_radius"]
    assert m["max_roll"] < 0.8  # it tilts (the middle link holds arches of different height level) but stays up


def test_sled_equal_loading_goes_straight() -> None:
    """Control: two equal, equally loaded beams do not turn; the differential loading is what turns the sled."""
    m = run("SledTurnLoad", 2.0, beam2_load=1.0)
    assert abs(math.degrees(m["turn_rate"])) < 0.5 and m["displacement"] > 0.05


def test_sled_roll_over() -> None:
    """Fig 5g-h.  The quick bend of the upper beam rolls the sled over laterally (about +pi: the upper beam's side
    lifts over the lower beam).  On the softer Crawl material (E = 1e7 Pa) it only tilts by ~50 deg and falls back."""
    m = run("SledRollOver", 1.0)
    assert m["roll"] == pytest.approx(math.pi, abs=0.5)
    m = run("SledRollOver", 1.0, young=1e7)
    assert 0.5 < m["max_roll"] < 1.2 and abs(m["roll"]) < 0.2


def test_section_31_material_forms_the_commanded_arcs() -> None:
    """The rule that sets the Sec 3.1 material (envs/modes/sec31.py; beamloco study arch-fidelity): the paper takes
    each bend as the commanded arc, and at E = 5e7 Pa even Hop's shallow arch (pi/6 per half), bent
    quasi-statically, rises to >= 90 % of its weightless (1e9 Pa) rise; at Crawl's 1e7 Pa only about half-way, while
    Crawl's deep bend forms to > 95 % there (so Crawl keeps 1e7 Pa)."""
    from beamloco.studies import arch_fidelity as arch

    sec31, crawl_e = MODES["Hop"].young, MODES["Crawl"].young
    assert all(MODES[name].young == sec31 for name in SEC31) and (sec31, crawl_e) == (5e7, 1e7)
    weightless = arch.com_rise(math.pi / 6, math.pi / 6, 1e9)
    assert arch.com_rise(math.pi / 6, math.pi / 6, sec31) / weightless > 0.9
    assert 0.4 < arch.com_rise(math.pi / 6, math.pi / 6, crawl_e) / weightless < 0.7
    crawl = arch.com_rise(math.pi / 2, math.pi / 2, crawl_e) / arch.com_rise(math.pi / 2, math.pi / 2, 1e9)
    assert crawl > 0.95
