"""MuJoCo's numerical options of a mode: integrator, solver, cone, contact softness (chosen by measurement).

A medium adds what it needs itself (the water's density and viscosity: :mod:`beamloco.envs.media.water`)."""

from __future__ import annotations

import mujoco

from beamloco.envs.constants import GRAVITY
from beamloco.envs.modes import ModeSpec

INTEGRATORS = {
    "discrete": mujoco.mjtIntegrator.mjINT_DISCRETE,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
}


def configure_options(mj: mujoco.MjSpec, spec: ModeSpec) -> None:
    """Numerical settings of ``spec`` on ``mj`` (the model page of the docs says why each)."""
    opt = mj.option
    opt.timestep = spec.timestep
    opt.integrator = INTEGRATORS[spec.integrator]
    # elliptic cones: pyramidal cones make Coulomb friction anisotropic and doubled the slithering speed (exploratory run)
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.solver = mujoco.mjtSolver.mjSOL_CG if spec.solver == "CG" else mujoco.mjtSolver.mjSOL_NEWTON
    # sparse: "auto" picks dense below 60 DOFs, which was 2x slower on the beam's contact-rich constraint rows
    opt.jacobian = mujoco.mjtJacobian.mjJAC_SPARSE
    opt.iterations = spec.solver_iterations
    opt.tolerance = spec.solver_tolerance
    opt.gravity = [0.0, 0.0, -GRAVITY]
    mj.default.geom.solref = [spec.contact_timeconst, 1.0]
    if spec.contact == "edges":
        # The edge spheres move inside their foot body at run time (Poisson offsets,
        # BeamEnv.update_contact_geometry), but the midphase tests a body's bounding-volume tree built at compile time:
        # a sphere lowered below its compiled box was not collided at all until the whole foot had sunk by the offset
        # (an extended, thickened segment carried no load; tests/test_square.py::test_lowered_edges_take_the_load).
        # Without the midphase every sphere pair goes to the narrow phase, which reads the current geom_pos; same
        # speed on these chains.
        opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
