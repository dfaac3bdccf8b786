"""Tests of the MuJoCo-free reference for the helical modes of Fig 8 (:mod:`beamloco.references.helix`): the
helix geometry of the pattern and its measurement, rolling on flat ground (closed form against a quasi-static Coulomb
chain) and the climbs around a pillar and inside a pipe (closed form against the chain's kinematics, squeeze budget).
Numpy only, a few seconds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from beamloco.actuation import surface_to_curvature
from beamloco.references.helix import (
    _axis_rotation,
    chain_envelope,
    _coulomb_planar,
    _part_free,
    _part_locked,
    climb_chain_kinematics,
    climb_no_slip,
    compare_compositions,
    centre_line,
    frame_curvature_torsion,
    helix_curvatures,
    helix_face_strains,
    helix_parameters,
    helix_roll_no_slip,
    helix_roll_quasi_static,
    measure_curvature_torsion,
    pattern_helix,
    recommend_radius,
    section_offsets,
    squeeze,
)

L, H = 2.0, 0.05
ROLL = dict(amplitude=0.2, n_waves=2.0)
PILLAR = dict(amplitude=0.12, n_waves=3.0)
PIPE = dict(amplitude=0.24, n_waves=3.0)


def helix_points(R: float, b: float, dpsi: float, n: int, phase: float = 0.3) -> np.ndarray:
    psi = phase + dpsi * np.arange(n)
    return np.stack([R * np.cos(psi), R * np.sin(psi), b * psi], axis=1)


@pytest.fixture(scope="module")
def roll_round():
    return helix_roll_quasi_static(section_vertices=32, n_segments=40, n_steps=100, n_cycles=2, **ROLL)


@pytest.fixture(scope="module")
def roll_boxes():
    return helix_roll_quasi_static(section_vertices=4, n_segments=40, n_steps=100, n_cycles=2, **ROLL)


# ------------------------------------------------------------------------------------------------ pattern
def test_pattern_is_the_actuation_convention():
    """The face strains give, through the package's own conversion, a curvature vector of constant magnitude 2T/h
    turning at -direction 2 pi n / L, and no axial strain."""
    s = np.linspace(0, 1, 101)
    for direction in (1, -1):
        f = helix_face_strains(s, 0.37, direction=direction, **ROLL)
        kp, ky, eps = surface_to_curvature(f, H, H)
        kp2, ky2 = helix_curvatures(s, 0.37, direction=direction, height=H, width=H, **ROLL)
        np.testing.assert_allclose(kp, kp2, atol=1e-12)
        np.testing.assert_allclose(ky, ky2, atol=1e-12)
        np.testing.assert_allclose(eps, 0.0, atol=1e-15)
        np.testing.assert_allclose(np.hypot(kp, ky), 2 * 0.2 / H, rtol=1e-12)
        ang = np.unwrap(np.arctan2(ky, kp))
        np.testing.assert_allclose(np.diff(ang) / (np.diff(s) * L), -direction * 2 * math.pi * 2 / L, rtol=1e-9)
    # the top face lags the left face by a quarter period
    f0, f1 = helix_face_strains(s, 0.0, **ROLL), helix_face_strains(s, 0.25, **ROLL)
    np.testing.assert_allclose(f1[0], f0[2], atol=1e-12)


def test_head_stretch():
    s = np.array([0.5, 0.8, 0.84, 0.9, 1.0])
    f = helix_face_strains(s, 0.0, head_amplitude=0.24, **PILLAR)  # head = last 1/(2n) = 1/6 of L
    amp = np.hypot(f[0], f[2])
    np.testing.assert_allclose(amp, [0.12, 0.12, 0.24, 0.24, 0.24], atol=1e-12)


# ----------------------------------------------------------------------------------------------- geometry
def test_helix_parameters_closed_form():
    hx = helix_parameters(8.0, -2 * math.pi, length=L)
    s2 = 64 + 4 * math.pi**2
    assert hx.radius == pytest.approx(8 / s2, rel=1e-14)
    assert hx.pitch_per_radian == pytest.approx(-2 * math.pi / s2, rel=1e-14)
    assert hx.handedness == "left" and helix_parameters(8.0, 1.0).handedness == "right"
    assert hx.q == pytest.approx(1 / math.sqrt(s2), rel=1e-14)
    assert hx.turns == pytest.approx(L * math.sqrt(s2) / (2 * math.pi), rel=1e-14)
    assert hx.arc_per_turn * hx.turns == pytest.approx(L, rel=1e-14)
    circle = helix_parameters(4.0, 0.0)
    assert circle.radius == pytest.approx(0.25) and circle.pitch == 0.0 and circle.handedness == "planar"
    assert circle.helix_angle == pytest.approx(math.pi / 2)
    # small curvature: a thin helix about a nearly straight axis, R -> kappa / tau^2
    thin = helix_parameters(1e-4, 10.0)
    assert thin.radius == pytest.approx(1e-6, rel=1e-6) and thin.helix_angle < 1e-4
    # the widest helix at fixed torsion: R = 1 / (2 |tau|) at kappa = |tau|
    assert helix_parameters(3.0, 3.0).radius == pytest.approx(1 / 6)
    assert max(helix_parameters(kk, 3.0).radius for kk in np.linspace(0.1, 10, 99)) <= 1 / 6


@pytest.mark.parametrize("composition", ["exp", "hinges"])
@pytest.mark.parametrize("direction", [1, -1])
def test_chain_is_the_helix(composition, direction):
    """The integrated frame chain is the closed-form helix: R and b within 0.5 % (fine chain), left-handed for
    direction +1."""
    for case in (ROLL, PILLAR, PIPE):
        ch = centre_line(n_segments=400, direction=direction, composition=composition, **case)
        m = measure_curvature_torsion(ch.nodes)
        hx = pattern_helix(direction=direction, **case)
        R = float(np.mean(m.radius))
        b = float(np.mean(m.pitch_per_radian))
        assert R == pytest.approx(hx.radius, rel=5e-3)
        assert b == pytest.approx(hx.pitch_per_radian, rel=5e-3)
        assert np.sign(b) == -direction


def test_measure_recovers_a_sampled_helix():
    """Exact for equally spaced samples of any helix (up to half a turn between samples), either handedness."""
    for R, b, dpsi in [(0.077, -0.061, 0.3), (0.05, 0.02, 1.2), (0.2, 0.5, 0.05), (0.03, -0.1, 2.9)]:
        m = measure_curvature_torsion(helix_points(R, b, dpsi, 30))
        s2 = R * R + b * b
        np.testing.assert_allclose(m.curvature, R / s2, rtol=1e-8)
        np.testing.assert_allclose(m.torsion, b / s2, rtol=1e-7)
        np.testing.assert_allclose(np.abs(m.axis[:, 2]), 1.0, atol=1e-9)
    circle = measure_curvature_torsion(helix_points(0.5, 0.0, 0.2, 10))
    np.testing.assert_allclose(circle.curvature, 2.0, rtol=1e-9)
    np.testing.assert_allclose(circle.torsion, 0.0, atol=1e-9)
    line = measure_curvature_torsion(np.outer(np.arange(6.0), [1.0, 2.0, 0.5]))
    assert np.all(line.curvature == 0) and np.all(line.torsion == 0)


def test_frames_give_the_material_curvature():
    """Exp chain: the frames return the prescribed joint curvatures and the torsion -direction k exactly.  Hinge
    chain (MuJoCo's): per-joint curvature within 1 % at N = 40, mean torsion within 0.1 %, the per-segment torsion
    oscillating by kappa^2 ds / 4 (so compare means over whole wavelengths)."""
    for direction in (1, -1):
        ch = centre_line(n_segments=40, direction=direction, **ROLL)
        f = frame_curvature_torsion(ch.rotations, ch.ds)
        np.testing.assert_allclose(f.kappa_pitch, ch.kappa_pitch, atol=1e-10)
        np.testing.assert_allclose(f.kappa_yaw, ch.kappa_yaw, atol=1e-10)
        np.testing.assert_allclose(f.twist, 0.0, atol=1e-10)
        np.testing.assert_allclose(f.torsion, -direction * 2 * math.pi, rtol=1e-9)
        rot = _axis_rotation("z", 0.7) @ _axis_rotation("x", -1.1)  # a common rotation (world frame) is irrelevant
        g = frame_curvature_torsion(np.einsum("ij,njk->nik", rot, ch.rotations), ch.ds)
        np.testing.assert_allclose(g.torsion, f.torsion, atol=1e-9)
    hi = centre_line(n_segments=40, composition="hinges", **ROLL)
    f = frame_curvature_torsion(hi.rotations, hi.ds)
    np.testing.assert_allclose(f.curvature, 8.0, rtol=1e-2)
    assert f.mean_torsion == pytest.approx(-2 * math.pi, rel=1e-3)
    assert math.sqrt(2) * np.std(f.torsion) == pytest.approx(8.0**2 * hi.ds / 4, rel=0.1)


def test_point_measure_discretisation():
    """The joints of the exp chain are an exact discrete helix whose continuum parameters approach the material
    ones as ds^2: torsion -2.7 % from the joints at N = 40 (use the frames, or N >= 80, for a 2 % test)."""
    errs = []
    for N in (40, 80, 160):
        m = measure_curvature_torsion(centre_line(n_segments=N, **ROLL).nodes)
        assert np.ptp(m.torsion) < 1e-9 * abs(m.mean_torsion)  # exactly uniform
        errs.append(m.mean_torsion / (-2 * math.pi) - 1)
        assert abs(m.mean_curvature / 8 - 1) < 2e-3
    assert errs[0] == pytest.approx(-0.0267, abs=1e-3)
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.02) and errs[1] / errs[2] == pytest.approx(4.0, rel=0.02)


def test_phase_turns_the_centre_line_rigidly():
    """t_bar only turns the exp chain's centre line about the tail tangent by 2 pi t_bar; the sections spin by
    -2 pi t_bar relative to it."""
    c0 = centre_line(**ROLL)
    for t in (0.13, 0.5, 0.91):
        ct = centre_line(t_bar=t, **ROLL)
        X = _axis_rotation("x", 2 * math.pi * t)
        np.testing.assert_allclose(ct.nodes, c0.nodes @ X.T, atol=1e-12)
        spun = np.einsum("ij,njk->nik", X.T, ct.rotations)
        np.testing.assert_allclose(spun, c0.rotations @ _axis_rotation("x", -2 * math.pi * t), atol=1e-12)


def test_compositions_differ_at_first_order_in_shape():
    """Two hinges in series: a twist (kappa ds)^2 sin(2 phi) / 4 per joint with zero mean; its accumulated wobble
    tilts the helix axis by O(ds) (halves with ds) while the mean curvature and torsion agree to O(ds^2)."""
    a, b = compare_compositions(n_segments=40, **ROLL), compare_compositions(n_segments=80, **ROLL)
    for r in (a, b):
        assert r["twist_max"] == pytest.approx(r["twist_bch"], rel=0.06)
        assert abs(r["twist_mean"]) < 1e-3 * r["twist_bch"]
        assert r["torsion_oscillation"] == pytest.approx(r["torsion_oscillation_estimate"], rel=0.05)
    assert a["axis_tilt"] / b["axis_tilt"] == pytest.approx(2.0, rel=0.1)
    assert a["aligned_max_deviation"] / b["aligned_max_deviation"] == pytest.approx(2.0, rel=0.15)
    assert abs(a["hinges"].mean_torsion / a["exp"].mean_torsion - 1) < 1e-3
    assert abs(b["hinges"].mean_curvature / b["exp"].mean_curvature - 1) < 1e-3


# ------------------------------------------------------------------------------------------------ rolling
def test_roll_closed_form():
    r = helix_roll_no_slip(**ROLL)
    kappa, k = 8.0, 2 * math.pi
    assert r.ratio == pytest.approx(k / kappa) and r.ratio == pytest.approx(math.pi * 2 * H / (0.2 * L))
    assert math.hypot(r.forward, r.lateral) == pytest.approx(2 * math.pi * H / 2, rel=1e-12)  # the spin, pi h
    assert r.forward == pytest.approx(0.12353, abs=1e-5) and r.lateral == pytest.approx(0.09702, abs=1e-5)
    assert r.forward_bl == pytest.approx(r.forward / L)
    assert r.forward > 0 and r.lateral > 0  # toward the head and to the left
    back = helix_roll_no_slip(direction=-1, **ROLL)
    assert back.forward == pytest.approx(-r.forward) and back.lateral == pytest.approx(r.lateral)
    # lateral faster only below T = pi n h / L
    assert helix_roll_no_slip(amplitude=0.1, n_waves=2.0).ratio > 1 > r.ratio


def test_roll_small_amplitude_limit():
    """T -> 0: forward -> (L/n) T (the contact fibre's strain), lateral -> pi h (a spinning straight rod)."""
    r = helix_roll_no_slip(amplitude=1e-4, n_waves=2.0)
    assert r.forward == pytest.approx(1.0 * 1e-4, rel=1e-3)
    assert r.lateral == pytest.approx(math.pi * H, rel=1e-6)


def test_roll_quasi_static_round_section_is_the_closed_form(roll_round):
    """An independent check of the no-roll principle: the settled Coulomb chain (round prisms) keeps its centre
    line from rolling by itself and moves at the closed-form no-slip speeds."""
    ns = roll_round.no_slip
    assert roll_round.forward_last == pytest.approx(ns.forward, rel=0.01)
    assert roll_round.lateral_last == pytest.approx(ns.lateral, rel=0.02)
    assert abs(roll_round.turn[-1]) < 0.005 and roll_round.axis_tilt < 0.01
    assert roll_round.slip_per_cycle < 0.02 * ns.total


def test_roll_quasi_static_boxes_tumble_faster(roll_boxes, roll_round):
    """Square sections roll on their corners: 1.37x the round speed, between a lone tumbling square (4/pi) and the
    corner radius (sqrt 2), with the same lateral / forward ratio k / kappa."""
    gain = roll_boxes.forward_last / roll_round.forward_last
    assert 4 / math.pi < gain < math.sqrt(2)
    assert gain == pytest.approx(1.37, abs=0.02)
    assert roll_boxes.lateral_last / roll_boxes.forward_last == pytest.approx(math.pi / 4, rel=0.03)


def test_roll_quasi_static_reversal_and_mu():
    """Reversing the wave flips the forward motion only; the Coulomb balance does not depend on mu."""
    kw = dict(section_vertices=32, n_segments=30, n_steps=60, n_cycles=1, **ROLL)
    a = helix_roll_quasi_static(**kw)
    b = helix_roll_quasi_static(direction=-1, **kw)
    assert b.forward_last == pytest.approx(-a.forward_last, rel=0.01)
    assert b.lateral_last == pytest.approx(a.lateral_last, rel=0.05)
    c = helix_roll_quasi_static(friction=0.9, **kw)
    np.testing.assert_array_equal(c.com, a.com)
    assert c.dissipation == pytest.approx(3 * a.dissipation, rel=1e-12)


def test_sequential_hinges_roll_the_helix(roll_boxes):
    """Two hinges in series (pitch then yaw at every joint, N = 40): the travelling wobble of the helix drags the
    centre line round its axis (a full roll per cycle) and reverses the lateral motion; alternating the hinge order
    from joint to joint removes the wobble and restores the exp chain's motion."""
    kw = dict(section_vertices=4, n_segments=40, n_steps=100, n_cycles=2, composition="hinges", **ROLL)
    seq = helix_roll_quasi_static(**kw)
    alt = helix_roll_quasi_static(order="alternate", **kw)
    assert abs(roll_boxes.roll[-1]) < 1e-6 and abs(alt.roll[-1]) < 1e-6
    assert seq.roll[-1] == pytest.approx(2 * math.pi, abs=0.05)
    assert seq.lateral_last < -0.3 and seq.slip_per_cycle > 10 * roll_boxes.slip_per_cycle
    assert alt.forward_last == pytest.approx(roll_boxes.forward_last, rel=0.01)
    assert alt.lateral_last == pytest.approx(roll_boxes.lateral_last, rel=0.03)


def test_chain_envelope():
    """The swept chain's radial extent about its axis tends to R -+ h/2 (round) and R -+ h/sqrt(2) (boxes); at
    N = 40 the chords shift it by ~1 mm (what a MuJoCo pillar or pipe radius must be referred to)."""
    off = section_offsets()
    hx = pattern_helix(**PIPE)
    fine_round = chain_envelope(n_segments=200, section_vertices=32, **PIPE)
    fine_box = chain_envelope(n_segments=200, **PIPE)
    assert fine_round["inner"] == pytest.approx(hx.radius - off["round"], rel=5e-3)
    assert fine_round["outer"] == pytest.approx(hx.radius + off["round"], rel=5e-3)
    assert fine_box["inner"] == pytest.approx(hx.radius - off["corner"], rel=1e-2)
    assert fine_box["outer"] == pytest.approx(hx.radius + off["corner"], rel=5e-3)
    coarse = chain_envelope(n_segments=40, **PIPE)
    assert 0.5e-3 < coarse["outer"] - (hx.radius + off["corner"]) < 2e-3
    assert coarse["centre_radius"] < hx.radius  # segment centres sit on chords, inside the helix


def test_coulomb_planar():
    """Consistent displacements stick (the rigid motion that cancels them); a lone heavy support sticks while the
    light ones slip."""
    rng = np.random.default_rng(3)
    r = rng.normal(size=(4, 2))
    u0 = np.array([0.01, -0.02, 0.03])
    a = -(u0[:2] + u0[2] * np.stack([-r[:, 1], r[:, 0]], axis=1))
    np.testing.assert_allclose(_coulomb_planar(a, r, np.full(4, 0.25)), u0, atol=1e-10)
    a2 = a.copy()
    a2[1:] += rng.normal(scale=0.01, size=(3, 2))
    u = _coulomb_planar(a2, r, np.array([0.7, 0.1, 0.1, 0.1]))
    res = a2 + u[:2] + u[2] * np.stack([-r[:, 1], r[:, 0]], axis=1)
    assert np.hypot(*res[0]) < 1e-9 and np.all(np.hypot(*res[1:].T) > 1e-6)


# ------------------------------------------------------------------------------------------ pillar and pipe
def test_climb_directions():
    """Around a pillar the beam climbs against the wave, inside a pipe with it; equal magnitude at equal T;
    reversing the wave reverses both."""
    for direction in (1, -1):
        pil = climb_no_slip("pillar", direction=direction, **PIPE)
        pip = climb_no_slip("pipe", direction=direction, **PIPE)
        assert not pil.with_wave and pip.with_wave
        assert np.sign(pil.speed) == -direction and np.sign(pip.speed) == direction
        assert pil.speed == pytest.approx(-pip.speed, rel=1e-12)
    assert climb_no_slip("pillar", direction=-1, **PILLAR).speed == pytest.approx(
        -climb_no_slip("pillar", **PILLAR).speed)


def test_climb_closed_form():
    """|V| per cycle = (L/n) T k / sqrt(kappa^2 + k^2) for a = h/2, i.e. the lead's wave-frame c kappa (h/2) |b| / q;
    at the paper's amplitudes the pipe is 1.57x faster, only because it runs at twice the amplitude."""
    for case, where in ((PILLAR, "pillar"), (PIPE, "pipe")):
        c = climb_no_slip(where, **case)
        hx = c.helix
        k = 2 * math.pi * case["n_waves"] / L
        lam = L / case["n_waves"]
        assert abs(c.speed) == pytest.approx(lam * case["amplitude"] * k / math.hypot(hx.curvature, k), rel=1e-12)
        assert abs(c.speed) == pytest.approx(lam * hx.curvature * H / 2 * abs(hx.pitch_per_radian) / hx.q, rel=1e-12)
    pil, pip = climb_no_slip("pillar", **PILLAR), climb_no_slip("pipe", **PIPE)
    assert pil.speed == pytest.approx(-0.07129, abs=1e-5) and pip.speed == pytest.approx(0.11209, abs=1e-5)
    assert abs(pip.speed / pil.speed) == pytest.approx(1.572, abs=1e-3)
    small = climb_no_slip("pipe", amplitude=1e-4, n_waves=3.0)  # small amplitude: (L/n) T
    assert small.speed == pytest.approx(L / 3 * 1e-4, rel=1e-4)


@pytest.mark.parametrize("where", ["pillar", "pipe"])
def test_climb_against_the_chain_kinematics(where):
    """Independent check on the chain: the section spin is -2 pi per cycle about the segment axis, the contact's
    material velocity is tangential, and the screw that stops it is the closed form (O(ds^2))."""
    case = PILLAR if where == "pillar" else PIPE
    for direction in (1, -1):
        num = climb_chain_kinematics(where, direction=direction, n_segments=400, **case)
        ref = climb_no_slip(where, direction=direction, **case)
        assert num["speed"] == pytest.approx(ref.speed, rel=5e-4)
        assert num["spin"] == pytest.approx(ref.spin, rel=5e-4)
        assert num["contact_radius"] == pytest.approx(ref.contact_radius, rel=5e-4)
        assert abs(num["radial"]) < 1e-12
        assert num["spin_measured"] == pytest.approx(-2 * math.pi, rel=1e-6) and num["spin_off_axis"] < 1e-6


def test_squeeze_kirchhoff_equals_energy():
    """The Kirchhoff line load M / (R'^2 - b'^2) of the uniform helix equals -dU/dR' / L_p (envelope theorem), for
    both branches; the free-torsion Ritz load is the derivative of its energy and never costs more energy."""
    EI, Lp, k = 1e6 * H**4 / 12, 2.0, 3 * math.pi
    for Rc, kappa0 in [(0.047, 4.8), (0.052, 9.6), (0.045, 9.6), (0.03, 4.8)]:
        sol = _part_locked(Rc, kappa0, k, Lp, EI)
        d = 1e-7
        dU = (_part_locked(Rc + d, kappa0, k, Lp, EI)["energy"] - _part_locked(Rc - d, kappa0, k, Lp, EI)["energy"])
        assert sol["f_n"] == pytest.approx(-dU / (2 * d) / Lp, rel=1e-5)
        fr = _part_free(Rc, kappa0, k, Lp, EI)
        assert fr["energy"] <= sol["energy"] * (1 + 1e-12)
        d = 1e-6
        dE = _part_free(Rc + d, kappa0, k, Lp, EI)["energy"] - _part_free(Rc - d, kappa0, k, Lp, EI)["energy"]
        assert fr["f_n"] == pytest.approx(-dE / (2 * d) / Lp, rel=2e-3)
    assert _part_locked(0.6 / k, 4.8, k, Lp, EI) is None  # wider than 1 / (2k): no locked helix


def test_squeeze_budget():
    """No force at the touching radius, growing with the interference, a pillar beyond the widest locked helix
    cannot be wrapped, the force is proportional to E, and the PillarClimb head (a wider helix) does not touch."""
    a = H / 2
    hx = pattern_helix(**PILLAR)
    touch = hx.radius - a
    assert squeeze(touch * 0.999, "pillar", **PILLAR).normal_force == 0.0
    forces = [squeeze(touch + d, "pillar", **PILLAR).normal_force for d in (0.001, 0.003, 0.006, 0.009)]
    assert all(x < y for x, y in zip(forces, forces[1:])) and forces[0] > 0
    limit = 1 / (2 * 3 * math.pi) - a
    assert not squeeze(limit + 1e-4, "pillar", **PILLAR).feasible
    assert squeeze(limit + 1e-4, "pillar", torsion="free", **PILLAR).feasible
    s1 = squeeze(touch + 0.005, "pillar", **PILLAR)
    s2 = squeeze(touch + 0.005, "pillar", young=2e6, **PILLAR)
    assert s2.normal_force == pytest.approx(2 * s1.normal_force, rel=1e-12)
    assert s1.weight == pytest.approx(1100 * L * H * H * 9.81)
    assert s1.parts[0].line_load > 0 and s1.parts[0].curvature > hx.curvature  # the pillar opens the helix
    head = squeeze(touch + 0.005, "pillar", head_amplitude=0.24, **PILLAR)
    assert head.parts[1].in_contact is False and head.parts[0].length == pytest.approx(L * 5 / 6)
    pipe = squeeze(pattern_helix(**PIPE).radius + a - 0.003, "pipe", **PIPE)
    assert pipe.parts[0].line_load > 0 and pipe.margin > 4
    assert pipe.climb.speed < climb_no_slip("pipe", **PIPE).speed  # squeezed onto the flatter branch: slower


def test_recommend_radius():
    for where, case in (("pillar", dict(head_amplitude=0.24, **PILLAR)), ("pipe", PIPE)):
        for off in section_offsets().values():
            rec = recommend_radius(where, margin=2.0, contact_offset=off, **case)
            assert rec["squeeze"].margin == pytest.approx(2.0, rel=1e-6)
            if where == "pillar":
                assert rec["touch"] < rec["radius"] < rec["limit"]
            else:
                assert rec["limit"] < rec["radius"] < rec["touch"]
    stiff = recommend_radius("pillar", margin=2.0, young=2e6, **PILLAR)
    soft = recommend_radius("pillar", margin=2.0, young=0.5e6, **PILLAR)
    assert stiff["interference"] < recommend_radius("pillar", margin=2.0, **PILLAR)["interference"] < \
        soft["interference"]


# -------------------------------------------------------------------------------------------------- errors
@pytest.mark.parametrize("call, match", [
    (lambda: squeeze(-0.01, "pillar"), "radius=-0.01"),
    (lambda: squeeze(0.0, "pipe"), "radius=0.0"),
    (lambda: squeeze(0.02, "pipe", **PIPE), "narrower than the beam"),
    (lambda: squeeze(0.05, "tube"), "where='tube'"),
    (lambda: squeeze(0.02, "pillar", torsion="loose"), "torsion='loose'"),
    (lambda: squeeze(0.02, "pillar", young=0.0), "young=0.0"),
    (lambda: pattern_helix(0.2, 2.0, height=0.05, width=0.04), "height=0.05 and width=0.04"),
    (lambda: helix_parameters(-1.0, 2.0), "kappa=-1.0"),
    (lambda: helix_parameters(1.0, math.nan), "k=nan"),
    (lambda: centre_line(n_segments=1), "n_segments=1"),
    (lambda: centre_line(composition="euler"), "composition='euler'"),
    (lambda: centre_line(direction=0), "direction=0"),
    (lambda: helix_face_strains([0.5], 0.0, head_amplitude=0.2, head_fraction=1.5), "head_fraction=1.5"),
    (lambda: measure_curvature_torsion(np.zeros((3, 3))), r"\(3, 3\)"),
    (lambda: frame_curvature_torsion(np.tile(np.eye(3), (4, 1, 1)), -0.1), "ds=-0.1"),
    (lambda: climb_no_slip("pillar", contact_offset=0.1, **PILLAR), "contact_offset=0.1"),
    (lambda: helix_roll_quasi_static(section_vertices=3), "section_vertices=3"),
    (lambda: recommend_radius("pillar", margin=-1.0), "margin=-1.0"),
])
def test_value_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()
