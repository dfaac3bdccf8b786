"""The media a beam moves on or in, one module each: :mod:`~beamloco.envs.media.ground`,
:mod:`~beamloco.envs.media.water`, :mod:`~beamloco.envs.media.sand` (free grains, DEM) and
:mod:`~beamloco.envs.media.rft` (granular resistive forces), behind one interface (:mod:`~beamloco.envs.media.base`).
:func:`beamloco.envs.model.medium_for` picks one from ``spec.medium``."""
