"""Rollouts in MuJoCo: a scene settled once, then open-loop batches (precomputed targets,
MuJoCo's threaded C ``rollout``) or a controller stepped at each decision interval.

- ``rollout``: ``BatchRunner``, settling, failure detection (raw arrays);
- ``recording``: raw arrays -> ``Signals`` (through the sensor declaration and the ground
  models' measurement), optional qpos / ground-state recording;
- ``simulator``: ``Simulator``, the two control sources;
- ``closed_loop``: the ``Controller`` interface and its loop;
- ``sensed``: what a controller is handed (``SensedSoFar``: sensed traces only).
"""

from tgpso.sim.closed_loop import Controller, SignalsSoFar, run_closed_loop
from tgpso.sim.recording import Recording, Trace, signals_from_sensordata
from tgpso.sim.rollout import BatchRunner, RolloutOutput, SettleError, rollout_failure
from tgpso.sim.sensed import PrivilegedTraceError, SensedSignals, SensedSoFar
from tgpso.sim.simulator import Simulator

__all__ = [
    "BatchRunner",
    "Controller",
    "PrivilegedTraceError",
    "Recording",
    "RolloutOutput",
    "SensedSignals",
    "SensedSoFar",
    "SettleError",
    "SignalsSoFar",
    "Simulator",
    "Trace",
    "rollout_failure",
    "run_closed_loop",
    "signals_from_sensordata",
]
