"""The interface of a medium: what the beam moves on or in.

A medium is one small object (:class:`Medium`) that the model builder and the environment ask, and that neither
names: what it adds to the scene (:meth:`~Medium.add_scene`), the options it needs (:meth:`~Medium.configure`),
what it adds to each segment and to the finished beam (:meth:`~Medium.dress_segment`, :meth:`~Medium.finish_beam`),
the beam's rest height in it (:meth:`~Medium.rest_height`), what a picture shows of it (:meth:`~Medium.backdrop`) and the forces it applies between control steps where
MuJoCo has no native model of them (:meth:`~Medium.between_steps`: once per control step, vectorised, never per
physics step, since ``mujoco.rollout`` and ``Batch`` cannot call Python inside a step).
"""

from __future__ import annotations

import abc
import dataclasses
from typing import ClassVar, Protocol

import mujoco
import numpy as np

from beamloco.envs.modes import ModeSpec
from beamloco.envs.view import Backdrop


@dataclasses.dataclass(frozen=True)
class BeamHandles:
    """What a medium's between-step forces need of a built environment: its model and data, the spec, and the
    beam's segment bodies."""

    model: mujoco.MjModel
    data: mujoco.MjData
    spec: ModeSpec
    ds: float
    """Segment length (m)."""
    segment_mass: float
    """Mass of one segment (kg)."""
    segment_bodies: np.ndarray
    """Body ids of the first beam's segments, tail to head."""
    all_segment_bodies: np.ndarray
    """Body ids of every segment (both beams of a sled)."""


class BetweenSteps(Protocol):
    """A medium's model of what MuJoCo does not compute itself, set once per control step."""

    def reset(self) -> None:
        """Back to the start of an episode (after ``mj_resetData``)."""

    def before_step(self) -> None:
        """Set the forces (or damping, or coefficients) for the coming control step from the current state."""


class Medium(abc.ABC):
    """One medium; :meth:`add_scene` and :meth:`rest_height` are its own, the other hooks add nothing by default."""

    name: ClassVar[str]
    """The value of :attr:`ModeSpec.medium` it implements."""

    def configure(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        """Options the medium needs beyond the mode's numerics (:func:`beamloco.envs.options.configure_options`)."""

    @abc.abstractmethod
    def add_scene(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        """What the medium adds to the scene (a floor, a sand bed, a view of the water)."""

    @abc.abstractmethod
    def rest_height(self, spec: ModeSpec) -> float:
        """Height (m) of the beam's centre line at reset, before ``init_height``."""

    def dress_segment(self, body: mujoco.MjsBody, spec: ModeSpec, ds: float, prefix: str, i: int) -> None:
        """What the medium adds to segment ``i`` right after its box (fluid slices, gravity compensation)."""

    def finish_beam(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        """What the medium adds once the beam is built, after its actuators (the RFT dampers)."""

    def between_steps(self, beam: BeamHandles) -> BetweenSteps | None:
        """The medium's between-step model for a built environment, or None when MuJoCo models it alone."""
        return None

    def backdrop(self, spec: ModeSpec) -> Backdrop:
        """What the medium shows around the beam in a picture, drawn at render time and never simulated: the
        ground the marks lie on (z = 0 by default: the floor), a water surface, a tint, shadows."""
        return Backdrop()


def segment_velocities(model: mujoco.MjModel, data: mujoco.MjData, bodies: np.ndarray) -> np.ndarray:
    """World linear velocity (m/s) of the origins (= centres) of ``bodies``, shape (n, 3), from MuJoCo's com-based
    velocities ``cvel`` (valid after a step or ``mj_forward``)."""
    cvel = data.cvel[bodies]
    root_com = data.subtree_com[model.body_rootid[bodies]]
    return cvel[:, 3:] + np.cross(cvel[:, :3], data.xpos[bodies] - root_com)
