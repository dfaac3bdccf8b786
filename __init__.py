"""beamloco: one soft elastic beam, driven by simple strain patterns, in MuJoCo Gymnasium environments.

``import beamloco`` registers every mode of :data:`MODES` with Gymnasium as ``beamloco/<Name>-v0`` and imports no
MuJoCo: :class:`BeamEnv`, the one attribute that needs it, is imported on first access (``beamloco.BeamEnv``,
``from beamloco import BeamEnv``; a module ``__getattr__``, PEP 562).  So the numpy layers,
:mod:`beamloco.actuation`, :mod:`beamloco.laws` and :mod:`beamloco.references`, import where MuJoCo and Gymnasium
are absent (``tests/test_layers.py``); without Gymnasium nothing is registered, as there is no registry to fill.
"""

import importlib
import os


def _default_gl_backend() -> str:
    """EGL if libEGL loads (Mesa's llvmpipe on CPU machines), else OSMesa with a warning, else rendering disabled.

    Must run before ``mujoco`` is imported: with ``MUJOCO_GL=egl`` and no libEGL, ``import mujoco`` itself fails.
    """
    import ctypes
    import ctypes.util
    import warnings

    def loads(name: str) -> bool:
        path = ctypes.util.find_library(name)
        try:
            return path is not None and ctypes.CDLL(path) is not None
        except OSError:
            return False

    if loads("EGL"):
        return "egl"
    if loads("OSMesa"):
        warnings.warn(
            "beamloco: libEGL not found, off-screen rendering falls back to OSMesa (MUJOCO_GL=osmesa); "
            "install libegl1 libegl-mesa0 libgl1-mesa-dri for EGL",
            stacklevel=3,
        )
        return "osmesa"
    return "disable"  # mujoco still imports; rendering then raises an error naming the packages


# Off-screen rendering backend, unless the user chose one.
if "MUJOCO_GL" not in os.environ:
    os.environ["MUJOCO_GL"] = _default_gl_backend()

from beamloco.envs.modes import MODES, ModeSpec, make_spec
from beamloco.envs.gait import paper_gait  # numpy only: the gait reads the spec, MuJoCo stays with the env

# Registration needs Gymnasium, nothing else here does: without it there is no registry to fill, and the numpy layers
# (actuation, laws, references) must still import.
try:
    from beamloco.envs.registration import register_all
except ModuleNotFoundError as missing:
    if missing.name != "gymnasium":
        raise
else:
    register_all()

_LAZY = {"BeamEnv": "beamloco.envs.beam_env"}
"""The attributes that import MuJoCo, and the module each comes from: loaded by :func:`__getattr__` on first access."""


def __getattr__(name: str):
    """PEP 562: import a MuJoCo-bound attribute of :data:`_LAZY` when it is first asked for, then keep it in the module
    (later lookups do not come here).  Any other name is an ``AttributeError``, which also lets ``from beamloco import
    rl`` fall through to importing the submodule."""
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = ["MODES", "ModeSpec", "BeamEnv", "make_spec", "paper_gait"]
__version__ = "0.1.0"
