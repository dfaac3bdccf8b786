"""The paper's open-loop gaits: pattern -> per-joint actuator targets, and the policy object that plays them."""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from beamloco.actuation import excitation_mask, surface_to_curvature
from beamloco.envs.modes import ModeSpec


def ramp(spec: ModeSpec, t_bar: float) -> float:
    """Amplitude factor of the paper gait at time ``t_bar`` (periods): linear from 0 over ``ramp_cycles``."""
    if spec.ramp_cycles <= 0.0:
        return 1.0
    return float(np.clip(t_bar / spec.ramp_cycles, 0.0, 1.0))


def gait_targets(spec: ModeSpec, joint_s_bar: np.ndarray, t_bar: float, scale: float = 1.0) -> np.ndarray:
    """Actuator controls (physical units: 1/m for bending, strain for axial) of the paper pattern at ``t_bar``.

    Ordered like the actuators: for each DOF in ``spec.dofs``, one entry per joint from tail to head; 0 at the joints
    of a damaged stretch (``spec.disabled``).
    """
    strains = spec.pattern(joint_s_bar, t_bar) * (scale * ramp(spec, t_bar))
    if spec.disabled:  # damaged stretches (Fig 12): no excitation
        strains = strains * excitation_mask(joint_s_bar, spec.disabled)
    kappa_pitch, kappa_yaw, eps_axial = surface_to_curvature(strains, spec.height, spec.width)
    by_dof = {"pitch": kappa_pitch, "yaw": kappa_yaw, "axial": eps_axial}
    return np.concatenate([by_dof[d] for d in spec.dofs])


def paper_gait(env: Any) -> Callable[[np.ndarray], np.ndarray]:
    """A policy ``policy(observation) -> action`` that plays the mode's paper pattern open loop.

    It reads the environment's clock (``env.unwrapped.data.time``) and evaluates the pattern at the middle of the
    coming control interval.  In ``action_mode="gait"`` the paper pattern is the zero action.
    """
    base = env.unwrapped

    def policy(observation: np.ndarray | None = None) -> np.ndarray:
        if base.action_mode == "gait":
            return np.zeros(base.action_space.shape, dtype=base.action_space.dtype)
        t_bar = (base.data.time + 0.5 * base.mode.control_dt) / base.mode.period
        ctrl = gait_targets(base.mode, base.layout.joint_s_bar, t_bar)
        return np.clip(ctrl / base.ctrl_limit, -1.0, 1.0).astype(base.action_space.dtype)

    return policy
