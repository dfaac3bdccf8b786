"""Physical laws shared by the environment and the references, in numpy only (no MuJoCo, no Gymnasium)."""
