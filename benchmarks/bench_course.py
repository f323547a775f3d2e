"""Closed-loop course walking speed (one core) and the estimator's error on every preset.

    nice -n 10 .venv/bin/python benchmarks/bench_course.py [--sensing-only | --speed-only]

Speed: the adaptive controller (robot sensing) walks rock:4,dry-sand:4,wet-loam:4 and
rock:4,sand:4,clay:4 on one rollout thread; simulated walking time / wall time of the closed
loop (MuJoCo, signals, estimator, classification, gait switches; scoring excluded), best of 3.
Sensing: each preset walked 10 s with its class's built-in gait (and the fixed gait); estimate
against the true sinkage of the same feet at the same instant, after two ramp-in cycles.
"""

from __future__ import annotations

import sys

from tgpso.control import SOIL_GAITS, TABLE1_GAITS, AdaptiveSettings, robot_thresholds
from tgpso.experiments.course_sensing import measure_sensing
from tgpso.gait.params import FIXED_GAIT
from tgpso.ground import SOIL_PRESETS, resolve_terrain
from tgpso.ground.courses import parse_course
from tgpso.tasks.course import CourseSettings, course_simulator, walk_course


def speed() -> None:
    for spec in ("rock:4,dry-sand:4,wet-loam:4", "rock:4,sand:4,clay:4"):
        course = parse_course(spec)
        soil = any(not g.uses_rigid_contact for g, _ in course.segments)
        table = SOIL_GAITS if soil else TABLE1_GAITS
        settings = CourseSettings()
        with course_simulator(course, settings) as sim:
            runs = [walk_course(sim, course, table, AdaptiveSettings(robot_thresholds(soil)),
                                settings, "adaptive") for _ in range(3)]
        best = max(runs, key=lambda r: r.time_s / r.wall_s)
        print(f"{spec:30s} walked {best.time_s:5.1f} s in {best.wall_s:5.2f} s wall: "
              f"{best.time_s / best.wall_s:5.1f} x real time (runs: "
              f"{', '.join(f'{r.time_s / r.wall_s:.1f}' for r in runs)})")


def sensing() -> None:
    print(f"{'preset':14s} {'gait L,H,f':22s} {'n':>3s} {'estimate mm':>12s} {'sd mm':>8s} "
          f"{'truth mm':>10s} {'error mm':>9s} {'rms mm':>8s} {'stance mean mm':>15s} "
          f"{'v m/s':>6s}")
    for name in ("rock", "sand", "clay", *SOIL_PRESETS):
        ground = resolve_terrain(name)
        table = TABLE1_GAITS if ground.uses_rigid_contact else SOIL_GAITS
        for gait in (table.gait_for(ground.terrain_class or "rock"), FIXED_GAIT):
            r = measure_sensing(ground, gait)
            g = ",".join(f"{v:.3g}" for v in gait.as_tuple())
            print(f"{name:14s} {g:22s} {r.n_landings:3d} {r.estimated_m * 1e3:12.4f} "
                  f"{r.estimated_std_m * 1e3:8.4f} {r.true_end_m * 1e3:10.4f} "
                  f"{r.error_m * 1e3:+9.4f} {r.rms_error_m * 1e3:8.4f} "
                  f"{r.true_mean_stance_m * 1e3:15.4f} {r.speed_mps:6.3f}")


if __name__ == "__main__":
    if "--sensing-only" not in sys.argv:
        speed()
    if "--speed-only" not in sys.argv:
        sensing()
