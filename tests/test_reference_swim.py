"""Tests of the MuJoCo-free swimming reference :mod:`beamloco.references.swim` (numpy; one optional check
of the element forces against MuJoCo's engine)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from beamloco.references.swim import (
    TERMS, element, element_forces, lighthill_speed, lighthill_thrust, swim_reference,
)

CHEAP = dict(n_s=101, n_steps=100, n_periods=3)


@pytest.fixture(scope="module")
def runs():
    """The default model (inertia, MuJoCo added mass) at Tmax = 0.1 / 0.2 / 0.3, coarse resolution."""
    return {amp: swim_reference(amplitude=amp, **CHEAP) for amp in (0.1, 0.2, 0.3)}


# ------------------------------------------------------------------------------------------ element forces
def test_element_forces_match_mujoco_engine():
    mujoco = pytest.importorskip("mujoco")
    rng = np.random.default_rng(3)
    for rx, ry, rz in [(0.05, 0.02, 0.025), (0.05, 0.02, 0.05), (0.1, 0.03, 0.02)]:
        el = element(segment_length=2 * rx, lateral=ry, vertical=rz, fluid_density=998.0, viscosity=0.9e-3)
        xml = f"""<mujoco><option density="998" viscosity="0.9e-3" gravity="0 0 0"/><worldbody><body>
        <freejoint/><geom type="ellipsoid" size="{rx} {ry} {rz}" fluidshape="ellipsoid" mass="1"/>
        </body></worldbody></mujoco>"""
        m = mujoco.MjModel.from_xml_string(xml)
        d = mujoco.MjData(m)
        for _ in range(10):
            vx, vy, w = rng.normal(size=3) * [0.3, 0.3, 2.0] * 10 ** rng.uniform(-3, 0)
            d.qvel[:] = [vx, vy, 0, 0, 0, w]  # body at the identity pose: world = local frame
            mujoco.mj_forward(m, d)
            ref = np.array([d.qfrc_fluid[0], d.qfrc_fluid[1], d.qfrc_fluid[5]])
            mine = sum(np.array(f) for f in element_forces(el, vx, vy, w).values()) * el.length
            assert np.allclose(mine, ref, rtol=1e-5, atol=1e-5 * np.max(np.abs(ref)))


def test_element_force_properties():
    el = element(segment_length=0.1, lateral=0.02, vertical=0.025)
    # Kutta lift: zero for purely axial or purely lateral motion, normal to v otherwise
    for v in [(0.2, 0.0), (0.0, 0.2)]:
        fx, fy, _ = element_forces(el, *v, 0.0, ("kutta",))["kutta"]
        assert abs(fx) < 1e-15 and abs(fy) < 1e-15
    vx, vy = 0.1, -0.07
    fx, fy, _ = element_forces(el, vx, vy, 0.0, ("kutta",))["kutta"]
    assert abs(fx * vx + fy * vy) < 1e-12 * math.hypot(fx, fy) and math.hypot(fx, fy) > 0
    # drag opposes v and is quadratic in v
    f1 = np.array(element_forces(el, vx, vy, 0.0, ("blunt",))["blunt"][:2])
    f2 = np.array(element_forces(el, 2 * vx, 2 * vy, 0.0, ("blunt",))["blunt"][:2])
    assert f1 @ np.array([vx, vy]) < 0 and np.allclose(f2, 4 * f1)
    # axial drag per length: the drag terms for v = (U, 0), and the slender limit C_s rho pi r_z / 2
    a, b = el.axial_drag
    u = 0.13
    f = element_forces(el, u, 0.0, 0.0, ("blunt", "slender", "viscous"))
    assert sum(x[0] for x in f.values()) == pytest.approx(-(a * u * u + b * u), rel=1e-12)
    slim = element(segment_length=200.0, lateral=0.01, vertical=0.025)
    assert slim.axial_drag[0] == pytest.approx(0.25 * 998.0 * math.pi * 0.025 / 2, rel=1e-3)


# ---------------------------------------------------------------------------------------------- Lighthill
def test_lighthill_thrust_vanishes_at_the_wave_speed():
    c = 2.0 / 2 / 4.0
    assert lighthill_thrust(c, amplitude=0.2) == pytest.approx(0.0, abs=1e-15)
    assert lighthill_thrust(0.5 * c, amplitude=0.2) > 0 > lighthill_thrust(1.5 * c, amplitude=0.2)
    assert lighthill_thrust(0.0, amplitude=0.2) > lighthill_thrust(0.5 * c, amplitude=0.2)
    ax = lighthill_speed(amplitude=0.2, wavelength="axis")
    assert lighthill_thrust(ax["c_w"], amplitude=0.2, wavelength="axis") == pytest.approx(0.0, abs=1e-15)
    assert ax["c_w"] == pytest.approx(ax["axial_contraction"] * c)


def test_lighthill_speed_balance_and_amplitude():
    res = {amp: lighthill_speed(amplitude=amp) for amp in (0.1, 0.2, 0.3)}
    for amp, r in res.items():
        assert 0 < r["slip"] < 1 and r["V"] < 0  # against the wave, slower than it
        assert sum(r["thrust_terms"].values()) == pytest.approx(0.0, abs=1e-12 * r["thrust"])
        assert r["thrust"] == pytest.approx(lighthill_thrust(r["U"], amplitude=amp), rel=1e-12)
    assert res[0.1]["U"] < res[0.2]["U"] < res[0.3]["U"]
    # tail amplitude / L of the prescribed shapes (half peak-to-peak of the trailing end)
    assert [round(res[a]["tail_amplitude_over_L"], 3) for a in (0.1, 0.2, 0.3)] == [0.048, 0.084, 0.099]
    assert lighthill_speed(amplitude=0.2, direction=-1)["V"] == pytest.approx(-res[0.2]["V"], rel=1e-9)


# ---------------------------------------------------------------------------------------- resistive force
def test_swims_against_the_wave(runs):
    fwd = runs[0.2]
    rev = swim_reference(amplitude=0.2, direction=-1, **CHEAP)
    assert fwd["V"] < 0 < rev["V"]
    assert rev["V"] == pytest.approx(-fwd["V"], rel=1e-3)
    assert abs(fwd["V_heading"]) == pytest.approx(fwd["speed"], rel=1e-6)  # along the mean heading


def test_speed_against_amplitude(runs):
    """|V| grows from Tmax 0.1 to 0.2 and falls at 0.3, where the body folds up (axial extent 0.28 L)."""
    v = {a: runs[a]["body_lengths_per_cycle"] for a in runs}
    assert v[0.1] < 0 and v[0.2] < 0 and v[0.3] < 0
    assert abs(v[0.2]) > abs(v[0.1]) > abs(v[0.3])
    assert -0.25 < v[0.2] < -0.2


def test_symmetric_wave_does_not_turn(runs):
    for r in runs.values():
        assert abs(r["heading_change_per_cycle"]) < 1e-6  # rad per cycle; the start transient decays
        assert abs(r["V_heading_lateral"]) < 1e-6 * r["speed"]
        assert r["periodicity"] < 1e-4


def test_kutta_term_makes_the_thrust(runs):
    full = runs[0.2]
    th = full["thrust"]
    # the mean forces balance, the Kutta lift is the propulsive one, the drag terms resist
    assert abs(sum(th.values())) < 1e-6 * th["kutta"]
    assert th["kutta"] > 0.95 * sum(f for f in th.values() if f > 0)
    assert th["blunt"] < 0 and th["slender"] < 0 and th["viscous"] < 0
    no_kutta = swim_reference(amplitude=0.2, terms=[t for t in TERMS if t != "kutta"], **CHEAP)
    # without the Kutta term the beam still swims the same way (drag anisotropy), ~15 % as fast (-0.033 L / cycle)
    ratio = no_kutta["V"] / full["V"]
    assert 0.05 < ratio < 0.25


def test_inertia_and_added_mass_variants():
    kw = dict(amplitude=0.2, **CHEAP)
    dyn = swim_reference(**kw)
    qs = swim_reference(inertia=False, **kw)
    full = swim_reference(added_mass="full", **kw)
    assert qs["V"] == pytest.approx(dyn["V"], rel=1e-2)
    assert full["V"] == pytest.approx(dyn["V"], rel=1e-2)
    # an element's full Kirchhoff force is d/dt of its own impulse: no mean force over a period
    assert abs(full["thrust"]["added_mass"]) < 1e-6 * full["thrust"]["kutta"]
    assert abs(sum(qs["thrust"].values())) < 1e-8 * qs["thrust"]["kutta"]


def test_convergence_in_resolution():
    ref = swim_reference(amplitude=0.2, n_s=201, n_steps=200, n_periods=3)["V"]
    assert swim_reference(amplitude=0.2, n_s=101, n_steps=200, n_periods=3)["V"] == pytest.approx(ref, rel=1e-2)
    assert swim_reference(amplitude=0.2, n_s=201, n_steps=50, n_periods=3)["V"] == pytest.approx(ref, rel=1e-2)
    assert swim_reference(amplitude=0.2, n_s=201, n_steps=200, n_periods=6)["V"] == pytest.approx(ref, rel=1e-2)


# ----------------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, name", [
    (dict(amplitude=0.0), "amplitude"), (dict(amplitude=1.5), "amplitude"), (dict(period=-1.0), "period"),
    (dict(length=0.0), "length"), (dict(n_s=4), "n_s"), (dict(n_steps=2), "n_steps"), (dict(n_periods=1), "n_periods"),
    (dict(direction=0), "direction"), (dict(terms=("kutta", "foo")), "terms"), (dict(terms="kutta"), "terms"),
    (dict(added_mass="lamb"), "added_mass"), (dict(inertia=False, added_mass="full"), "added_mass"),
    (dict(fluidcoef=(0.5, 0.25, 1.5, 1.0)), "fluidcoef"), (dict(lateral_semi_axis=-0.01), "lateral_semi_axis"),
    (dict(viscosity=-1.0), "viscosity"), (dict(n_segments=1), "n_segments"), (dict(body_density=0), "body_density"),
    (dict(inertia="yes"), "inertia"),
])
def test_swim_reference_rejects_bad_input(kwargs, name):
    args = dict(amplitude=0.2, **CHEAP)
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        swim_reference(**args)


@pytest.mark.parametrize("call, name", [
    (lambda: lighthill_speed(amplitude=0.2, wavelength="body"), "wavelength"),
    (lambda: lighthill_speed(amplitude=-0.2), "amplitude"),
    (lambda: lighthill_speed(amplitude=0.2, fluid_density=0.0), "fluid_density"),
    (lambda: lighthill_speed(amplitude=0.2, n_t=3), "n_t"),
    (lambda: lighthill_thrust(-0.1, amplitude=0.2), "speed"),
    (lambda: element(segment_length=0.1, lateral=0.0, vertical=0.02), "lateral"),
])
def test_lighthill_and_element_reject_bad_input(call, name):
    with pytest.raises(ValueError, match=name):
        call()
