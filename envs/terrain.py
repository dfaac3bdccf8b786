"""Terrain parts (the paper's Section 4): uneven ground, a block, a crevice and a wire on the floor of a ground mode.

Each is a small scene part (``add(mj, spec, medium)``, as :mod:`beamloco.envs.parts`), chosen by the spec's
:class:`~beamloco.envs.modes.config.TerrainConfig` (:func:`terrain_parts`).  All are static geoms in the floor's
collision group with the floor's zero friction, so the beam's own friction acts on them as on the floor, and the
physics of a mode without a terrain is the same bit for bit (nothing is built).

The uneven ground is a MuJoCo height field: a Gaussian random surface (:func:`rough_heights`), seeded, of a given
RMS height and correlation length, resting on the floor.  Its heights are known here, so the beam's start is
raised over them (:func:`start_lift`) and a test can compare MuJoCo's surface with them.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import mujoco
import numpy as np

from beamloco.envs.constants import BOX_BITS, GROUND_BITS
from beamloco.envs.media.base import Medium
from beamloco.envs.modes import ModeSpec
from beamloco.envs.modes.config import TerrainConfig

MAX_ROUGH_POINTS = 1001
"""Most height-field points per side: a finer grid is refused (with what would fit), since MuJoCo's collision of a box
with the field walks the grid cells under it."""
POINTS_PER_CORRELATION = 4
"""Grid points per correlation length of the uneven ground: enough for a smooth bump of that width."""
SLAB = 0.02
"""Thickness (m) of a crevice's ceiling."""
TERRAIN_RGBA = (0.55, 0.5, 0.42, 1.0)
"""Colour of the block and the wire: an earthy brown, apart from the grey floor."""
CEILING_RGBA = (0.55, 0.5, 0.42, 0.35)
"""A crevice's ceiling, translucent so that a camera above sees the beam under it."""


def _static(**fields) -> dict:
    """The floor's collision settings: the scene's group, colliding with the beam's boxes, friction 0 (MuJoCo takes
    the larger coefficient of a pair, so the beam's acts)."""
    return dict(contype=GROUND_BITS, conaffinity=GROUND_BITS | BOX_BITS, condim=3, friction=[0.0, 0.0, 0.0], **fields)


# --------------------------------------------------------------------------------------------- uneven ground
@dataclasses.dataclass(frozen=True)
class RoughGrid:
    """The uneven ground's heights on its grid: ``heights[i, j]`` (m above the floor) at ``(x[j], y[i])`` (m)."""

    x: np.ndarray
    y: np.ndarray
    heights: np.ndarray

    @property
    def cell(self) -> float:
        """Grid spacing (m)."""
        return float(self.x[1] - self.x[0])


@functools.lru_cache(maxsize=4)
def rough_grid(terrain: TerrainConfig, length: float) -> RoughGrid:
    """The grid of the uneven ground of ``terrain`` round a beam of ``length`` (m): a square of side ``rough_extent``
    centred on the beam's start (x = y = 0), ``POINTS_PER_CORRELATION`` points per correlation length (a ValueError
    naming the values if that is more than ``MAX_ROUGH_POINTS`` a side).  Cached (a build asks for it twice: the
    height field and the start height), so its arrays are read-only."""
    side, corr = terrain.rough_extent, terrain.rough_correlation
    n = int(math.ceil(side / corr * POINTS_PER_CORRELATION)) + 1
    if n > MAX_ROUGH_POINTS:
        raise ValueError(
            f"rough_extent={side:g} m at rough_correlation={corr:g} m needs {n} height-field points a side "
            f"({POINTS_PER_CORRELATION} per correlation length), more than {MAX_ROUGH_POINTS}: a smaller extent (at "
            f"most {(MAX_ROUGH_POINTS - 1) * corr / POINTS_PER_CORRELATION:.3g} m) or a longer correlation length")
    u = np.linspace(-side / 2, side / 2, n)
    grid = RoughGrid(u.copy(), u.copy(), rough_heights(terrain, n))
    for array in (grid.x, grid.y, grid.heights):
        array.setflags(write=False)
    return grid


def rough_heights(terrain: TerrainConfig, n: int) -> np.ndarray:
    """Heights (m, ``(n, n)``, rows along y) of the uneven ground: white noise from ``rough_seed`` filtered to a
    Gaussian autocorrelation exp(-r^2 / l^2) (a Gaussian kernel of standard deviation l / 2, applied by FFT on a grid
    padded by four l so that the noise does not wrap), scaled to RMS ``rough_rms`` and zero mean inside the taper,
    then tapered to its lowest value over two correlation lengths at the border and lifted so that the lowest point
    is on the floor (heights >= 0: the field rests on the floor, its mean about three RMS above it)."""
    side, corr, rms = terrain.rough_extent, terrain.rough_correlation, float(terrain.rough_rms or 0.0)
    cell = side / (n - 1)
    pad = int(math.ceil(4 * corr / cell))
    m = n + 2 * pad
    noise = np.random.default_rng(terrain.rough_seed).standard_normal((m, m))
    k = np.fft.fftfreq(m, d=cell) * 2 * math.pi
    sigma = corr / 2
    kernel = np.exp(-0.5 * sigma**2 * (k[:, None] ** 2 + k[None, :] ** 2))
    field = np.fft.ifft2(np.fft.fft2(noise) * kernel).real[pad:pad + n, pad:pad + n]
    u = np.linspace(0.0, side, n)
    edge = np.minimum(u, side - u) / (2 * corr)
    w1 = np.where(edge >= 1.0, 1.0, 0.5 - 0.5 * np.cos(np.pi * np.clip(edge, 0.0, 1.0)))
    window = w1[:, None] * w1[None, :]
    interior = window == 1.0
    field -= field[interior].mean()
    field *= rms / max(float(np.sqrt(np.mean(field[interior] ** 2))), 1e-300)
    low = float(field.min())
    return (field - low) * window


def surface_height(grid: RoughGrid, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
    """Height (m) of the uneven ground at ``(x, y)`` as MuJoCo's height field has it: the grid's cells split into two
    triangles along the diagonal from ``(x[j], y[i])`` to ``(x[j+1], y[i+1])``, linear on each; 0 (the floor)
    outside the grid."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    c = grid.cell
    fx, fy = (x - grid.x[0]) / c, (y - grid.y[0]) / c
    n = len(grid.x)
    inside = (fx >= 0) & (fy >= 0) & (fx <= n - 1) & (fy <= n - 1)
    j = np.clip(np.floor(fx).astype(int), 0, n - 2)
    i = np.clip(np.floor(fy).astype(int), 0, n - 2)
    a, b = np.clip(fx - j, 0.0, 1.0), np.clip(fy - i, 0.0, 1.0)
    h = grid.heights
    h00, h10, h01, h11 = h[i, j], h[i, j + 1], h[i + 1, j], h[i + 1, j + 1]
    lower = a >= b  # the triangle (00, 10, 11) below the diagonal
    z = np.where(lower, h00 + a * (h10 - h00) + b * (h11 - h10), h00 + b * (h01 - h00) + a * (h11 - h01))
    return np.where(inside, z, 0.0)


class UnevenGround:
    """The uneven ground: a height field geom ``rough`` over the floor (:func:`rough_grid`), coloured as the floor."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        grid = rough_grid(spec.terrain, spec.length)
        top = float(grid.heights.max())
        half = spec.terrain.rough_extent / 2
        n = len(grid.x)
        # MuJoCo normalises the elevation to [0, 1] and scales it by size[2]; rows run from -y to +y (bottom to top)
        mj.add_hfield(name="rough", size=[half, half, max(top, 1e-9), 0.05], nrow=n, ncol=n,
                      userdata=(grid.heights / max(top, 1e-300)).ravel().tolist())
        mj.worldbody.add_geom(name="rough", type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname="rough",
                              pos=[0.0, 0.0, 0.0], rgba=[0.72, 0.7, 0.64, 1.0], **_static())


# ----------------------------------------------------------------------------------------- block, crevice, wire
def ahead(spec: ModeSpec, distance: float, extent: float) -> tuple[float, float]:
    """The x range (m) of something ``extent`` long along x whose near face is ``distance`` from the beam's end at
    the start: ahead of the head (x >= L / 2) for ``distance >= 0``, behind the tail (x <= -L / 2) otherwise."""
    end = spec.length / 2
    if distance >= 0:
        return end + distance, end + distance + extent
    return -end + distance - extent, -end + distance


class Block:
    """A box ``block`` on the floor across the path (:attr:`TerrainConfig.block_height` and its fields)."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        t = spec.terrain
        x0, x1 = ahead(spec, t.block_distance, t.block_depth)
        mj.worldbody.add_geom(name="block", type=mujoco.mjtGeom.mjGEOM_BOX,
                              size=[t.block_depth / 2, t.block_width / 2, t.block_height / 2],
                              pos=[(x0 + x1) / 2, 0.0, t.block_height / 2], rgba=list(TERRAIN_RGBA), **_static())


class Crevice:
    """A crevice: a ceiling slab ``crevice`` whose underside is ``crevice_clearance`` over the floor, open at both ends
    and at its sides (:attr:`TerrainConfig.crevice_clearance` and its fields)."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        t = spec.terrain
        x0, x1 = ahead(spec, t.crevice_distance, t.crevice_length)
        mj.worldbody.add_geom(name="crevice", type=mujoco.mjtGeom.mjGEOM_BOX,
                              size=[t.crevice_length / 2, t.crevice_width / 2, SLAB / 2],
                              pos=[(x0 + x1) / 2, 0.0, t.crevice_clearance + SLAB / 2], rgba=list(CEILING_RGBA),
                              **_static())


class Wire:
    """A horizontal wire or branch ``wire`` along x through y = 0 (:attr:`TerrainConfig.wire_radius` and its
    fields), centred on x = 0 (over the beam's start)."""

    def add(self, mj: mujoco.MjSpec, spec: ModeSpec, medium: Medium) -> None:
        t = spec.terrain
        mj.worldbody.add_geom(name="wire", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                              size=[t.wire_radius, t.wire_length / 2, 0.0], pos=[0.0, 0.0, t.wire_height],
                              quat=[math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0], rgba=list(TERRAIN_RGBA),
                              **_static())


def obstacle_span(spec: ModeSpec) -> tuple[str, tuple[float, float], bool] | None:
    """The obstacle a run is measured against: the block's (else the crevice's) geom name, its x range (m) and
    whether it lies ahead of the head (True) or behind the tail; None without either."""
    t = spec.terrain
    if t is None:
        return None
    if t.block_height is not None:
        return "block", ahead(spec, t.block_distance, t.block_depth), t.block_distance >= 0
    if t.crevice_clearance is not None:
        return "crevice", ahead(spec, t.crevice_distance, t.crevice_length), t.crevice_distance >= 0
    return None


def terrain_parts(spec: ModeSpec) -> list:
    """The terrain parts of ``spec``, in build order (none for a flat floor)."""
    t = spec.terrain
    if t is None or t.empty:
        return []
    return ([UnevenGround()] if t.rough else []) + ([Block()] if t.block_height is not None else []) + (
        [Crevice()] if t.crevice_clearance is not None else []) + ([Wire()] if t.wire_radius is not None else [])


def start_lift(spec: ModeSpec) -> float:
    """Height (m) the beam's start is raised by so that it rests on the uneven ground: the highest point of the
    ground under its footprint (the rectangle of its length and width, a segment's length beyond each end); 0 on a
    flat floor."""
    t = spec.terrain
    if t is None or not t.rough:
        return 0.0
    grid = rough_grid(t, spec.length)
    ds = spec.length / spec.n_segments
    half = spec.length / 2 + ds
    x = np.linspace(-half, half, max(int(math.ceil(2 * half / grid.cell * 2)), 2) + 1)
    y = np.linspace(-spec.width, spec.width, max(int(math.ceil(2 * spec.width / grid.cell * 2)), 2) + 1)
    xx, yy = np.meshgrid(x, y)
    return float(surface_height(grid, xx, yy).max())
