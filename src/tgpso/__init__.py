"""tgpso: terrain-aware gait optimisation for a hexapod robot on MuJoCo."""

__version__ = "0.1.0"
