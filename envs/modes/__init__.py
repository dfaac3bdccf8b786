"""Mode specifications: one frozen :class:`ModeSpec` per paper mode, one registry :data:`MODES`.

The dataclass, the registry and :func:`make_spec` live in :mod:`.spec`; the entries, one file per paper section, in
:mod:`.sec2` (crawling, slithering), :mod:`.sec31` (the crawling beam's modes, Figs 3-5), :mod:`.sec32`
(turning and spinning by differential excitation, Fig 6c-e), :mod:`.sec322` (wheeling: on the ground, a ring,
between walls, Fig 7), :mod:`.sec323` (helix rolling: on the ground, round a pillar, inside a pipe, Fig 8),
:mod:`.sec324` (square waves: turning over, squirming, creeping, Fig 9), :mod:`.media`
(swimming in water and in sand, Fig 10), :mod:`.damage` (tolerance to a damaged stretch, Fig 12) and :mod:`.sec4`
(terrain: uneven ground, obstacles; Section 4).  Importing this package registers them in that order.
"""

from beamloco.envs.modes.spec import (
    DOFS, MODES, Check, ModeSpec, add, end_segments, make_spec, override_keys, setting,
)
from beamloco.envs.modes import sec2, sec31, sec32, sec322, sec323, sec324, media, damage, sec4  # noqa: F401, E501  (registers the modes, in this order)

__all__ = ["DOFS", "MODES", "Check", "ModeSpec", "add", "end_segments", "make_spec", "override_keys", "setting"]
