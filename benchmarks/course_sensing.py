"""Re-measure the robot-estimate thresholds (``estimate-table1``, ``estimate-soil``) and write
them where the registry reads them.

    python benchmarks/course_sensing.py                      # check against the data file
    python benchmarks/course_sensing.py --write [--version N] [--out FILE]

Each set walks its three reference grounds 10 s each with its built-in gait table (about 6 s
on one core in all) and takes the mean classified estimate per class; the thresholds sit at
the geometric means of neighbouring references (``tgpso.experiments.course_sensing``).  A set
whose references agree with the data file at their written digits is reproduced and kept as
written; one that differs needs ``--write --version N`` (N above the file's) to become set vN.
Without ``--write`` the exit status is 1 if any set differs.

    python benchmarks/course_sensing.py --errors

prints instead the course README's table of the estimator on slopes and rough ground
(``tgpso.experiments.course_sensing.shape_error_rows``: rock and dry-sand level and at -10,
-5, +5, +10 degrees, generated rough rock; each walked 10 s with its class's built-in gait,
with the level estimator and slope-aware; about 30 s on one core).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from tgpso.experiments.course_sensing import (
    ESTIMATE_SET_DEFINITIONS,
    conditions_now,
    measure_references,
    recalibrated,
    reproduces,
    shape_error_rows,
)
from tgpso.terrain.estimate_thresholds import (
    estimate_calibrations_text,
    estimate_thresholds_path,
    read_estimate_calibrations,
)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--write", action="store_true", help="write the data file")
    p.add_argument("--version", type=int, default=None,
                   help="the version a set that differs becomes (above the file's)")
    p.add_argument("--out", type=Path, default=None,
                   help="file to write (default: the package's data file)")
    p.add_argument("--errors", action="store_true",
                   help="print the estimator's error on slopes and rough ground instead")
    args = p.parse_args(argv)
    if args.errors:
        print_errors()
        return 0
    path = estimate_thresholds_path()
    previous = read_estimate_calibrations(path) if path.is_file() else {}
    command = shlex.join(["python", "benchmarks/course_sensing.py", "--write",
                          *(["--version", str(args.version)] if args.version else [])])
    found, differs = [], False
    for definition in ESTIMATE_SET_DEFINITIONS:
        before = previous.get(definition.name)
        measured = {c: r.classified_m for c, r in measure_references(definition).items()}
        same = before is not None and reproduces(before, definition, measured)
        differs |= not same
        print(f"{definition.name}: "
              f"{f'reproduces set v{before.version}' if same and before else 'differs'}")
        for cls, ground in definition.references.items():
            stored = before.reference_estimate_m[cls] if before else float("nan")
            print(f"  {cls:5s} {ground:9s} file {stored:<11.6g} m, measured "
                  f"{measured[cls]:.6g} m")
        if args.write:
            try:
                found.append(recalibrated(definition, before, measured, args.version, command,
                                          conditions_now(definition)))
            except ValueError as exc:
                print(f"course_sensing: {exc}", file=sys.stderr)
                return 2
    if args.write:
        target = args.out or path
        target.write_text(estimate_calibrations_text(found), encoding="utf-8")
        print(f"wrote {target}")
        return 0
    return 1 if differs else 0


def print_errors() -> None:
    """The README's table (mm; errors are estimate - truth of the same feet, same instant)."""
    print("| ground | surface | landings | truth mm | level: mean error mm | level: worst mm | "
          "slope-aware: mean error mm | slope-aware: worst mm | sensed slope deg | "
          "roughness mm |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for row in shape_error_rows():
        lv, aw = row.level, row.aware
        print(f"| {row.case.preset} | {row.case.label} | {aw.n_landings} | "
              f"{aw.true_end_m * 1e3:.3f} | {lv.error_m * 1e3:+.3f} | {lv.max_error_m * 1e3:.3f} | "
              f"{aw.error_m * 1e3:+.3f} | {aw.max_error_m * 1e3:.3f} | {aw.slope_deg:+.2f} | "
              f"{aw.roughness_m * 1e3:.3f} |", flush=True)


if __name__ == "__main__":
    sys.exit(main())
