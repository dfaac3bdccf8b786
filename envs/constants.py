"""Physical and model constants that several layers share (the bottom layer: imports nothing of beamloco)."""

GRAVITY = 9.81
"""Gravitational acceleration (m/s^2), along -z."""

# Collision groups (MuJoCo contype / conaffinity bits): the scene and the ground = 1, the segment boxes = 2
# (self-contact), the edge spheres collide with the ground only.
GROUND_BITS = 1
BOX_BITS = 2
FLUID_GROUP = 3
"""Geom group of the fluid slices (hidden in the default render)."""
HIDDEN_GROUP = 5
"""Geom group a view moves geoms to that no viewer could see in the frame at hand (MuJoCo's default ``mjvOption``
leaves groups 3-5 out of a picture): drawing only, no physics reads a geom's group."""

AIRBORNE_CLEARANCE = 1e-3
"""Clearance (m) above which a body without scene contact counts as airborne: the soft contact lets a crawling beam
lose contact for single steps at micrometre heights, which is not leaving the ground."""
