"""``medium="sand"`` (Fig 10b, DEM): the beam buried in a bed of free spherical grains.

A box (floor and four walls) holds free spheres of ``grain_radius`` (:class:`~beamloco.envs.modes.config.SandConfig`);
every contact -- grain on grain, grain on beam, grain on floor or wall -- is MuJoCo's soft contact with one friction
coefficient (``grain_friction``, the paper's 0.3 "for every contact") and one ``solref`` (``contact_timeconst``, the
paper's "uniform normal parameters").  No grain-level shortcuts: the grains are MuJoCo bodies.

The bed is settled once and cached (:func:`settled_grains`): grains dropped from a jittered lattice around a static
stand-in for the straight beam settle under gravity, those above the target surface are scraped off, the rest settle
again.  The env's grain bodies are *built at* the cached positions, so ``mj_resetData`` restores the settled bed and
an episode starts without settling.  The cache key is every input of the settling (bed, grains, beam section,
contact); beds shipped with the package live in ``assets/sandbed/``, others are settled on first use into
``$BEAMLOCO_CACHE`` (default ``~/.cache/beamloco``) -- ``beamloco study sand-bed --part settle`` rebuilds the shipped
ones.  The bed's geometry (:func:`bed_surface`, :func:`bed_extent`) is also the RFT medium's
(:mod:`beamloco.envs.media.rft`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from beamloco.envs.constants import HIDDEN_GROUP
from beamloco.envs.media.base import Medium
from beamloco.envs.modes import ModeSpec
from beamloco.envs.options import configure_options
from beamloco.envs.parts import add_floor
from beamloco.envs.view import Backdrop

BED_VERSION = 5
"""Bumped when the settling procedure changes (part of the cache key)."""
LATTICE_GAP = 1.02
"""Initial lattice spacing of the grains, in largest diameters (jittered by 4 % of a radius)."""
SETTLE_SPEED = 2e-3
"""A bed counts as settled when 99 % of its grains move slower than this (m/s); a few rattlers in the top layer keep
moving for seconds without changing the bed."""
RELAX_SECONDS = 0.3
"""Simulated seconds of undamped relaxation before the final calm (see :func:`settle_bed`)."""
SETTLE_MAX_SECONDS = 3.0
"""Simulated seconds of settling at most, per stage."""
BROADPHASE_BYTES = 4.4
"""Stack the broadphase may take per body pair (bytes, of ``nb^2``): the 4.0 measured (add_grains) plus 10 %."""
GRAIN_RGBA = (0.85, 0.72, 0.45, 0.35)
"""Grains are drawn translucent so that the buried beam shows through (Fig 10b's video must show both)."""
BED_FLOOR_RGBA = (0.74, 0.62, 0.39, 1.0)
"""The bed's floor is drawn in the colour of the sand seen through several layers of translucent grains: a frame
draws only the grains a viewer can see (:class:`VisibleGrains`), and the floor stands in for the buried rest."""
VISIBLE_BAND = 4.0
"""Grains whose centre lies within this many largest grain radii of the beam's side, horizontally, are drawn at any
depth (the disturbance the swimming beam leaves), besides the top layer."""
GRAIN_SLICES, GRAIN_STACKS = 8, 6
"""Tessellation of the drawn spheres in a bed's model (``<visual><quality numslices numstacks>``; MuJoCo's defaults
28 and 16).  A grain is a few pixels across in a frame of the bed, where the default's ~900 triangles a sphere times
thousands of grains made drawing most of the main job's time; the frames look the same (``docs/benchmarks.md``
has the frame cost).  Drawing only, no physics."""


# ------------------------------------------------------------------------------------------------ geometry
def nominal_beam_height(spec: ModeSpec) -> float:
    """Height (m) of the beam's centre line with ``bed_below`` of sand under its bottom face (floor at z = 0)."""
    return spec.sand.bed_below + spec.height / 2


def bed_surface(spec: ModeSpec) -> float:
    """Height (m) of the (levelled) sand surface: ``burial_depth`` of sand over the beam's top face."""
    return spec.sand.bed_below + spec.height + spec.sand.burial_depth


def bed_extent(spec: ModeSpec) -> tuple[float, float, float, float]:
    """``(x0, x1, y0, y1)`` (m): the bed's inner walls; centred on ``bed_center_x`` along the beam's axis."""
    half_l, half_w = spec.sand.bed_length / 2, spec.sand.bed_width / 2
    return spec.sand.bed_center_x - half_l, spec.sand.bed_center_x + half_l, -half_w, half_w


def inside_bed(spec: ModeSpec, grains: np.ndarray) -> np.ndarray:
    """Which grains (``(n, 4)``: centre and radius, m) have their centre between the bed's inner walls.  A few of the
    grains dropped from above the walls bounce over them while the bed settles and come to rest on the floor outside;
    they are no part of the bed and are removed (:func:`settle_bed`, and on loading beds settled before that)."""
    x0, x1, y0, y1 = bed_extent(spec)
    x, y = grains[:, 0], grains[:, 1]
    return (x > x0) & (x < x1) & (y > y0) & (y < y1)


def _lattice(spec: ModeSpec, rng: np.random.Generator, top: float) -> np.ndarray:
    """Initial grains ``(n, 4)``: centres (m) on a jittered cubic lattice filling the bed up to ``top``, outside the
    straight beam, and radii (m) spread uniformly by +-``grain_size_spread`` (a monodisperse lattice drops into
    columns and crystallises)."""
    r = spec.sand.grain_radius
    r_max = r * (1.0 + spec.sand.grain_size_spread)
    a = 2.0 * r_max * LATTICE_GAP
    x0, x1, y0, y1 = bed_extent(spec)
    xs = np.arange(x0 + r_max * 1.05, x1 - r_max * 1.05 + 1e-9, a)
    ys = np.arange(y0 + r_max * 1.05, y1 - r_max * 1.05 + 1e-9, a)
    zs = np.arange(r_max * 1.05, top, a)
    p = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1).reshape(-1, 3)
    p += rng.uniform(-0.04 * r, 0.04 * r, p.shape)
    zc = nominal_beam_height(spec)
    clear = 1.05 * r_max
    inside = (np.abs(p[:, 0]) < spec.length / 2 + clear) & (np.abs(p[:, 1]) < spec.width / 2 + clear) & (
        np.abs(p[:, 2] - zc) < spec.height / 2 + clear
    )
    p = p[~inside]
    radii = r * (1.0 + spec.sand.grain_size_spread * rng.uniform(-1.0, 1.0, len(p)))
    return np.column_stack([p, radii])


def add_bed_box(mj: mujoco.MjSpec, spec: ModeSpec, visible_walls: bool = True) -> None:
    """Floor and four walls of the bed (colliding with grains and beam)."""
    add_floor(mj)
    x0, x1, y0, y1 = bed_extent(spec)
    t, hz = 0.02, bed_surface(spec) + 2 * spec.sand.grain_radius
    rgba = [0.55, 0.5, 0.45, 0.25 if visible_walls else 0.0]
    for name, pos, size in (
        ("wall_x0", [x0 - t, 0.5 * (y0 + y1), hz / 2], [t, (y1 - y0) / 2 + 2 * t, hz / 2]),
        ("wall_x1", [x1 + t, 0.5 * (y0 + y1), hz / 2], [t, (y1 - y0) / 2 + 2 * t, hz / 2]),
        ("wall_y0", [0.5 * (x0 + x1), y0 - t, hz / 2], [(x1 - x0) / 2, t, hz / 2]),
        ("wall_y1", [0.5 * (x0 + x1), y1 + t, hz / 2], [(x1 - x0) / 2, t, hz / 2]),
    ):
        mj.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, pos=pos, size=size, rgba=rgba,
                              friction=[0.0, 0.0, 0.0], condim=3)


def add_grains(mj: mujoco.MjSpec, spec: ModeSpec, grains: np.ndarray, other_bodies: int) -> None:
    """One free body with one sphere geom per grain (``grains``: ``(n, 4)`` centre and radius, m), built at its
    centre (its qpos0), friction ``grain_friction``; ``other_bodies``: at least how many bodies the model has besides
    the grains (the world, the beam or its stand-in), which the broadphase's memory grows with."""
    mu = spec.sand.grain_friction
    for i, (x, y, z, r) in enumerate(grains):
        body = mj.worldbody.add_body(name=f"grain{i}", pos=[float(x), float(y), float(z)])
        body.add_freejoint(name=f"grain{i}")
        body.add_geom(name=f"grain{i}", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[float(r), 0.0, 0.0],
                      density=spec.sand.grain_density, friction=[mu, 0.0, 0.0], condim=3, rgba=list(GRAIN_RGBA))
    # arena: the 1709-grain bed swimming used 13 MB for its contacts (data.maxuse_arena; ~2.4 contacts and 7.6
    # constraint rows per grain, sparse Jacobian): 20 kB per grain is a 5x margin.  MuJoCo's broadphase takes its
    # stack on top of that: a list of every possible body pair (nb (nb - 1) / 2 pairs of 4 bytes, whatever the bed)
    # and, when the grains' extents overlap along its sweep axis as in the lattice dropped to settle, as much again
    # (measured: 4.0 nb^2 bytes in all for 2290 and 9918 bodies).  Sized below that, a short beam's bed -- more
    # grains in the lattice -- overflowed the stack in mj_broadphase while it settled.
    n = len(grains)
    nb = n + other_bodies
    mj.memory = int(32e6 + 2e4 * n + BROADPHASE_BYTES * nb * nb)


# ------------------------------------------------------------------------------------------------ settling
def bed_key(spec: ModeSpec) -> dict[str, Any]:
    """Every input of the settled state (the cache key): the physical bed, not the run's numerics (the bed is
    settled with its own, :func:`_settle_model`), so one settled bed serves every timestep and solver setting."""
    bed = ("grain_radius", "grain_size_spread", "grain_density", "grain_friction", "burial_depth", "bed_below",
           "bed_length", "bed_width", "bed_center_x", "bed_seed")
    beam = ("length", "height", "width", "friction", "contact_timeconst")
    return {"version": BED_VERSION, **{k: getattr(spec.sand, k) for k in bed}, **{k: getattr(spec, k) for k in beam}}


def bed_file_name(spec: ModeSpec) -> str:
    """The settled bed's file name: a digest of :func:`bed_key` (shipped in ``assets/sandbed/`` or cached)."""
    digest = hashlib.sha1(json.dumps(bed_key(spec), sort_keys=True).encode()).hexdigest()[:12]
    return f"sandbed_{digest}.npz"


SHIPPED = Path(__file__).resolve().parents[2] / "assets" / "sandbed"
"""Settled beds shipped with the package (the registered defaults)."""


def cache_dir() -> Path:
    return Path(os.environ.get("BEAMLOCO_CACHE", Path.home() / ".cache" / "beamloco")) / "sandbed"


def _settle_model(spec: ModeSpec, grains: np.ndarray) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The bed with a static box in place of the straight beam, for settling."""
    mj = mujoco.MjSpec()
    # the settling's own numerics, independent of the run's: dt = contact_timeconst / 2.5, 20 CG iterations
    configure_options(mj, dataclasses.replace(spec, timestep=spec.contact_timeconst / 2.5, integrator="implicitfast",
                                              solver="CG", solver_iterations=20, solver_tolerance=1e-6))
    add_bed_box(mj, spec)
    # the straight beam, free only to sink: the grains under it settle under its weight
    standin = mj.worldbody.add_body(name="beam_standin", pos=[0.0, 0.0, nominal_beam_height(spec)])
    standin.add_joint(name="beam_standin", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0])
    standin.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[spec.length / 2, spec.width / 2, spec.height / 2],
                     friction=[spec.friction, 0, 0], density=spec.density)
    add_grains(mj, spec, grains, other_bodies=2)  # the world and the stand-in
    m = mj.compile()
    return m, mujoco.MjData(m)


def _grain_state(d: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """Grain centres ``(n, 3)`` and velocities ``(n, 3)`` of a settle model (after the stand-in's one DOF)."""
    return d.qpos[1:].reshape(-1, 7)[:, :3], d.qvel[1:].reshape(-1, 6)[:, :3]


def _calm(m: mujoco.MjModel, d: mujoco.MjData, seconds: float) -> float:
    """Bring a dropped bed to rest: viscous damping on every grain DOF (time constant 0.05 s) and 10 noslip
    iterations (soft-contact friction otherwise lets the pile creep at ~1 mm/s), until 99 % of the grains move
    slower than SETTLE_SPEED (at least 0.3 s, at most ``seconds``); returns the simulated time it took."""
    mass = m.body_mass[m.dof_bodyid]
    inertia = np.where(np.arange(m.nv) % 6 < 3, mass, m.body_inertia[m.dof_bodyid, 0])
    inertia[0] = mass[0]  # the stand-in's slide
    m.dof_damping[:] = inertia / 0.05
    m.opt.noslip_iterations = 10
    t0, chunk = d.time, max(1, int(round(0.05 / m.opt.timestep)))
    while d.time - t0 < seconds:
        mujoco.mj_step(m, d, nstep=chunk)
        v = _grain_state(d)[1]
        if d.time - t0 >= 0.3 and float(np.sqrt(np.quantile(np.sum(v * v, axis=1), 0.99))) < SETTLE_SPEED:
            break
    m.dof_damping[:] = 0.0
    m.opt.noslip_iterations = 0
    return float(d.time - t0)


def settle_bed(spec: ModeSpec, verbose: bool = False) -> dict[str, Any]:
    """Settle a fresh bed for ``spec``: drop (1 s of free fall), calm, scrape the grains whose centre lies above the
    surface, calm again.  Returns the grains (``(n, 4)``: centre and radius, m) and what it took."""
    t0 = time.perf_counter()
    rng = np.random.default_rng(spec.sand.bed_seed)
    surface = bed_surface(spec)
    # a cubic lattice at 2.04 largest radii (solid fraction ~0.4) packs to ~0.58 when dropped: fill 1.5x as high
    start = _lattice(spec, rng, surface * 1.5 + 2 * spec.sand.grain_radius)
    m, d = _settle_model(spec, start)
    mujoco.mj_step(m, d, nstep=int(round(1.0 / m.opt.timestep)))
    t1 = 1.0 + _calm(m, d, SETTLE_MAX_SECONDS)
    grains = np.column_stack([_grain_state(d)[0], start[:, 3]])
    grains = grains[(grains[:, 2] < surface) & inside_bed(spec, grains)]  # scrape, and drop grains that jumped the walls
    m, d = _settle_model(spec, grains)
    t2 = _calm(m, d, SETTLE_MAX_SECONDS)
    # then RELAX_SECONDS as the run will see it (no damping, no noslip): what would give way at the first step of an
    # episode gives way here
    mujoco.mj_step(m, d, nstep=int(round(RELAX_SECONDS / m.opt.timestep)))
    d.qvel[:] = 0.0
    t2 += _calm(m, d, SETTLE_MAX_SECONDS) + RELAX_SECONDS
    final = np.column_stack([_grain_state(d)[0], grains[:, 3]])
    v = _grain_state(d)[1]
    out = {"grains": final, "beam_z": nominal_beam_height(spec) + float(d.qpos[0]), "dropped": len(start),
           "settle_seconds": (t1, t2), "wall": time.perf_counter() - t0,
           "speed_99": float(np.sqrt(np.quantile(np.sum(v * v, axis=1), 0.99)))}
    if verbose:
        print(f"settled {len(start)} -> {len(final)} grains in {t1:.2f} + {t2:.2f} s simulated, "
              f"{out['wall']:.1f} s wall, 99 % below {out['speed_99']:.2g} m/s", flush=True)
    return out


def settled_bed(spec: ModeSpec) -> dict[str, Any]:
    """The settled bed for ``spec``: ``grains`` (``(n, 4)``: centre and radius, m) and ``beam_z`` (m, the beam's
    settled centre height); shipped, cached, or settled now (and cached).  Memoised per key in the process."""
    name = bed_file_name(spec)
    if name in _LOADED:
        return _LOADED[name]
    for folder in (SHIPPED, cache_dir()):
        path = folder / name
        if path.exists():
            with np.load(path) as f:
                grains = f["grains"]
                _LOADED[name] = {"grains": grains[inside_bed(spec, grains)], "beam_z": float(f["beam_z"])}
            return _LOADED[name]
    res = settle_bed(spec)
    if len(res["grains"]) == 0:
        raise ValueError(f"empty bed: no grain fits (grain_radius={spec.sand.grain_radius:g} m, bed {bed_key(spec)})")
    save_bed(cache_dir() / name, spec, res)
    _LOADED[name] = {"grains": res["grains"], "beam_z": res["beam_z"]}
    return _LOADED[name]


_LOADED: dict[str, dict[str, Any]] = {}


def settled_grains(spec: ModeSpec) -> np.ndarray:
    """The settled grains of :func:`settled_bed`."""
    return settled_bed(spec)["grains"]


def save_bed(path: Path, spec: ModeSpec, res: dict[str, Any]) -> Path:
    """Write a settled bed (atomically: parallel workers settling the same bed never read half a file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp.npz")
    np.savez_compressed(tmp, grains=res["grains"], beam_z=res["beam_z"], key=json.dumps(bed_key(spec), sort_keys=True),
                        settle_seconds=np.array(res["settle_seconds"]), speed_99=res["speed_99"])
    tmp.replace(path)
    return path


# ------------------------------------------------------------------------------------------------ the medium
class Sand(Medium):
    """``medium="sand"``: the box and the settled grains (:func:`settled_grains`); MuJoCo contact is the whole model
    between steps, and ``mj_resetData`` restores the settled bed."""

    name = "sand"

    def add_scene(self, mj: mujoco.MjSpec, spec: ModeSpec) -> None:
        mj.visual.quality.numslices, mj.visual.quality.numstacks = GRAIN_SLICES, GRAIN_STACKS
        add_bed_box(mj, spec)
        x0, x1, y0, y1 = bed_extent(spec)
        mj.worldbody.add_geom(name="bed_floor", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0.5 * (x0 + x1), 0.5 * (y0 + y1),
                              5e-4], size=[0.5 * (x1 - x0), 0.5 * (y1 - y0), 5e-4], rgba=list(BED_FLOOR_RGBA),
                              contype=0, conaffinity=0)  # drawn only
        # the world, the beam's segments and what the builder adds round them (a closure, links): a few more
        add_grains(mj, spec, settled_grains(spec), other_bodies=spec.n_segments + 8)

    def backdrop(self, spec: ModeSpec) -> Backdrop:
        """The marks (trail, start, scale) lie on the sand's surface; only the grains a viewer sees are drawn."""
        return Backdrop(ground=bed_surface(spec), cull=VisibleGrains(spec))

    def rest_height(self, spec: ModeSpec) -> float:
        """Where the beam came to rest when the bed settled around it (a few mm below nominal: its weight presses
        into the soft grain contacts)."""
        return float(settled_bed(spec)["beam_z"])


class VisibleGrains:
    """The grains a frame draws (:attr:`~beamloco.envs.view.Backdrop.cull`): the top layer (centres within two
    largest radii of the surface), which is what a viewer sees of the bed, and, at any depth, those within
    :data:`VISIBLE_BAND` largest radii of the beam's side (horizontally: the grains it pushes, which show through the
    translucent top layer); the others, buried under the top layer away from the beam, are hidden
    (:data:`~beamloco.envs.constants.HIDDEN_GROUP`) and the bed's floor shows their colour.  Drawing only: a grain's
    geom group is read by no physics."""

    def __init__(self, spec: ModeSpec) -> None:
        r_max = spec.sand.largest_grain
        self.top = bed_surface(spec) - 2.0 * r_max
        """Height (m) above which a grain's centre is in the top layer."""
        self.band = spec.width / 2 + VISIBLE_BAND * r_max
        """Horizontal distance (m) from a segment's centre within which a grain is drawn at any depth."""
        self._grains: np.ndarray | None = None

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData, segments: np.ndarray) -> None:
        if self._grains is None:
            self._grains = np.array([g for g in range(model.ngeom) if model.geom(g).name.startswith("grain")])
        p = data.geom_xpos[self._grains]
        d2 = ((p[:, None, :2] - np.asarray(segments)[None, :, :2]) ** 2).sum(axis=2).min(axis=1)
        seen = (p[:, 2] > self.top) | (d2 < self.band**2)
        model.geom_group[self._grains] = np.where(seen, 0, HIDDEN_GROUP)
