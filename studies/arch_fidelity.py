"""Does the commanded arc form under the beam's own weight?  The paper's premise, measured per section 3.1 bend.

The paper's kinematics take the bent beam as "a circular arc with central angle theta" (Sec 2.1).  A soft beam of
the section 3.1 size (L = 1 m, h = d = 0.05 m, rho = 1100 kg/m^3) sags under its own weight, and the shallower the
commanded bend, the more.  For every distinct bend of the section 3.1 modes (half angles theta_tail, theta_head),
the beam is bent quasi-statically (P = 16 s, measured at the end of the bending half) and the rise of its centre of
mass above its resting height is compared with the same bend at E = 1e9 Pa (where weight no longer matters).
Crawl's beam and friction, N = 40, dt = 0.5 ms, contact time constant 2 ms.  The section 3.1 material is chosen by
this measurement (envs/modes/sec31.py): the softest E on the ladder at which every bend but the turn-over curl (limited
by self-contact) forms to >= 90 %; the reading says whether the registered E is that one (~1 min).
"""

from __future__ import annotations

import argparse
import math

from beamloco.envs.beam_env import BeamEnv
from beamloco.envs.gait import paper_gait
from beamloco.envs.modes import MODES
from beamloco.studies.harness import Study, Table

PI = math.pi
BENDS = {  # label: (theta_tail, theta_head), the half angles of the modes' paper gaits
    "Hop": (PI / 6, PI / 6),
    "CurvedTurn, SledRollOver, SledTurnLoad lower beam": (PI / 3, PI / 3),
    "Crawl, SledTurnLength, SledTurnLoad upper beam": (PI / 2, PI / 2),
    "JumpForward": (7 * PI / 6, PI / 2),
    "Rise": (7 * PI / 6, 5 * PI / 6),
    "TurnOverLeft (TurnOverRight mirrored)": (7 * PI / 6, PI),
}
MODULI = (1e7, 2e7, 5e7, 1e9)
"""Young's moduli (Pa); the last one is the weightless reference."""


def com_rise(theta_tail: float, theta_head: float, young: float) -> float:
    """Centre-of-mass rise (m) at the end of a quasi-static bend to the given half angles."""
    env = BeamEnv(
        "Crawl", young=young, theta_tail=theta_tail, theta_head=theta_head, period=16.0, n_segments=40,
        timestep=0.0005, frame_skip=20, contact_timeconst=0.002,
    )
    obs, _ = env.reset(seed=0)
    gait = paper_gait(env)
    for _ in range(int(round(0.5 * env.mode.period / env.mode.control_dt))):
        obs, *_ = env.step(gait(obs))
    return float(env.com()[2] - 0.5 * env.mode.height)


def rule_modulus(frac: dict[str, list[float]]) -> float | None:
    """The Sec 3.1 material rule: the softest E on the ladder at which every bend but the self-limited turn-over
    curl rises to >= 90 % of its weightless rise (None: no E on the ladder does)."""
    bends = [k for k in BENDS if not k.startswith("TurnOver")]
    return next((e for i, e in enumerate(MODULI[:-1]) if all(frac[k][i] >= 0.9 for k in bends)), None)


def reading(frac: dict[str, list[float]]) -> str:
    """The paragraph under the table, from the measured fractions ``frac[bend][modulus index]``."""
    labels = list(BENDS)
    deep = min(frac[k][0] for k in labels[2:5])
    curl = frac[labels[5]]
    rule = rule_modulus(frac)
    sec31 = MODES["Hop"].young
    verdict = (
        f"the softest E on this ladder at which every other bend forms to >= 90 % is {rule:.0e} Pa, "
        + ("the registered section 3.1 material." if rule == sec31 else f"NOT the registered {sec31:.0e} Pa.")
        if rule
        else "no E on this ladder forms every other bend to >= 90 %."
    )
    return (
        f"Reading: at E = {MODULI[0]:.0e} Pa (Crawl's material) Hop's shallow arch forms to"
        f" {frac['Hop'][0]:.0%} under its own weight and the pi/3 bends to {frac[labels[1]][0]:.0%}; the deeper"
        f" bends of Crawl, Rise and the jumps to >= {deep:.0%}.  The turn-over curl forms to"
        f" {curl[0]:.0%}-{curl[-2]:.0%} from {MODULI[0]:.0e} to {MODULI[-2]:.0e} Pa: it closes on itself"
        f" (13 pi / 6 > 2 pi), so self-contact rather than weight limits it, and the rule leaves it out.  Rule:"
        f" {verdict}"
    )


def row(label: str, rises: list[float]) -> str:
    tt, th = BENDS[label]
    cells = " | ".join(f"{1e3 * r:.1f} mm ({r / rises[-1]:.0%})" for r in rises)
    return f"| {label} | {tt / PI:.3g} pi, {th / PI:.3g} pi | {cells} |"


def bends(args: argparse.Namespace) -> Table:
    head = " | ".join(f"E = {e:.0e} Pa" for e in MODULI)
    return Table(
        head=[f"| bend (modes) | half angles | {head} |", "|---|---|" + "---:|" * len(MODULI)],
        cases=list(BENDS),
        run=lambda label: [com_rise(*BENDS[label], e) for e in MODULI],
        row=row,
        record=lambda label, rises: {"bend": label, "half_angles": BENDS[label], "young": MODULI, "rise": rises},
        tail=lambda done: ["", reading({label: [r / rises[-1] for r in rises] for label, rises in done})],
    )


STUDY = Study(
    name="arch-fidelity",
    measures="How far each section 3.1 bend forms under the beam's weight, against E; the Sec 3.1 material rule.",
    writes="results/arch_fidelity.md (+ .json)",
    out="results/arch_fidelity.md",
    title=lambda args: [
        "# Arch fidelity: does the commanded bend form under the beam's weight?",
        "",
        "Centre-of-mass rise at the end of a quasi-static bend (P = 16 s) and, in brackets, as a fraction of the same "
        "bend at E = 1e9 Pa.",
        "",
    ],
    parts={"bends": bends},
    doc=__doc__,
)
