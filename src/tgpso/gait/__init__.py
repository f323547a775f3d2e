"""Pure-NumPy gait: parameters and bounds, tripod foot trajectories, leg IK/FK."""
