"""``medium="ground"``: a flat floor (Secs 2-3.1); MuJoCo's contact is the whole model."""

from __future__ import annotations

import mujoco

from beamloco.envs.media.base import Medium
from beamloco.envs.modes import ModeSpec
from beamloco.envs.parts import add_floor
from beamloco.envs.terrain import start_lift


class Ground(Medium):
    name = "ground"

    def add_scene(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        add_floor(mj)

    def rest_height(self, spec: ModeSpec) -> float:
        """The beam lies on the floor, its centre line at h / 2, raised over uneven ground to rest on its highest
        point under the beam (:func:`~beamloco.envs.terrain.start_lift`)."""
        return spec.height / 2 + start_lift(spec)
