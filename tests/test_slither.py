"""Slither (Fig 2 / Fig 6b): direction set by the Poisson ratio, and MuJoCo against the independent reference."""

import functools

import pytest

from beamloco.envs.reference import eq_speed, slither_reference
from beamloco.envs.runner import run_paper_gait

CYCLES = 3.0  # 1 settling cycle (ramp) + 2 measured


@functools.cache
def measured(amplitude: float, poisson: float) -> tuple[float, float]:
    """MuJoCo's steady speed along the mean heading, as V / c, and the wave speed c (m/s)."""
    r = run_paper_gait("Slither", cycles=CYCLES, amplitude=amplitude, poisson=poisson)
    assert not r.warnings, r.warnings
    c = r.spec.length / r.spec.pattern.n_waves / r.spec.period
    return r.metrics["speed_heading"] / c, c


def test_negative_poisson_moves_with_the_wave_positive_against_it():
    v_neg, _ = measured(0.2, -0.3)
    v_pos, _ = measured(0.2, 0.3)
    assert v_neg > 0.05, v_neg  # with the wave = toward the head
    assert v_pos < 0.0, v_pos  # against the wave
    assert abs(v_neg) > abs(v_pos)


# max(15 %, 0.02 c), the criterion.  nu = 0 at Tmax = 0.2 is a known disagreement: with no Poisson offset both
# edge spheres of a segment touch, and the load split between them is set by the tilt of the (out-of-plane rigid)
# chain, not by a rule; MuJoCo gives ~0.13 c against 0.076 c (centre-line contact) or 0.041 c (both edges equally
# loaded) in the reference.  See README "Slithering: MuJoCo against the reference".
CASES = [(t, nu) for t in (0.05, 0.1, 0.2) for nu in (-0.3, 0.0, 0.3)]
KNOWN_GAP = {(0.2, 0.0)}


@pytest.mark.parametrize("amplitude, poisson", CASES)
def test_mujoco_agrees_with_quasi_static_reference(amplitude, poisson):
    v_mj, c = measured(amplitude, poisson)
    v_ref = slither_reference(amplitude=amplitude, poisson=poisson)["V_heading_over_c"]
    v_eq = eq_speed(amplitude=amplitude, n_waves=2.0, poisson=poisson, length=2.0, height=0.05, period=4.0) / c
    ratio = v_eq / v_ref if v_ref else float("nan")
    print(f"Tmax={amplitude} nu={poisson}: MuJoCo {v_mj:+.4f} c, reference {v_ref:+.4f} c, Eq {v_eq:+.4f} c "
          f"(Eq/reference {ratio:.2f})")
    tol = max(0.15 * abs(v_ref), 0.02)
    if (amplitude, poisson) in KNOWN_GAP:
        assert abs(v_mj - v_ref) > tol, "known gap closed: remove it from KNOWN_GAP and from README"
        pytest.xfail(f"known gap: MuJoCo {v_mj:+.3f} c vs reference {v_ref:+.3f} c at nu = 0")
    assert abs(v_mj - v_ref) <= tol, (v_mj, v_ref)
