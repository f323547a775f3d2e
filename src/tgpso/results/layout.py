"""Where each kind of results folder keeps what, and how to tell a folder's kind.

Kinds (one frozen path class each)::

    optimize   RunFolder        config.json, evaluations.csv, checkpoint.json (while running),
                                result.json (finished), timing.json
    compare    CompareFolder    compare.json, runs/<terrain>/<algorithm>/seed<k>/ (run folders),
                                data/evaluations.csv.gz and data/runs.csv (the compact data the
                                report is computed from), the report's tables and figures
    reproduce  ReproduceFolder  a compare folder and cross_terrain.csv, timing.json, optionally
                                landscape/<terrain>/ and sensitivity/<terrain>/sensitivity.json
    landscape  LandscapeFolder  config.json, evaluations.csv.gz, checkpoint.json (while
                                running), landscape.json (finished), timing.json
    course     CourseFolder     a folder of optimize run folders, one per terrain (the gait
                                tables' runs, docs/results/course/gaits/<table>/)
    sensitivity                 sensitivity.json and its README (tgpso sensitivity)
    landscapes                  a folder of landscape folders, one per terrain (a reproduce
                                folder's landscape/)

``folder_kind`` tells them apart by the files they hold (nothing is parsed), so a reader can
say "DIR is an optimize folder; report takes a compare or reproduce folder" rather than name the
file it missed (``require_kind``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "COMPARE",
    "COURSE",
    "DATA_DIR",
    "DESCRIPTIONS",
    "EVALUATIONS_FILE",
    "KINDS",
    "LANDSCAPE",
    "LANDSCAPES",
    "LANDSCAPE_DIR",
    "LANDSCAPE_FILE",
    "OPTIMIZE",
    "REPRODUCE",
    "SENSITIVITY",
    "SENSITIVITY_FILE",
    "CompareFolder",
    "CourseFolder",
    "LandscapeFolder",
    "ReproduceFolder",
    "RunFolder",
    "folder_kind",
    "kind_phrase",
    "require_kind",
]

OPTIMIZE, COMPARE, REPRODUCE, LANDSCAPE, COURSE, SENSITIVITY, LANDSCAPES = (
    "optimize", "compare", "reproduce", "landscape", "course", "sensitivity", "landscapes")
KINDS = (OPTIMIZE, COMPARE, REPRODUCE, LANDSCAPE, COURSE, SENSITIVITY, LANDSCAPES)
"""The kinds of results folder, each named after the command that writes it (a course folder
holds the optimize runs a course's gait table is made from)."""
DESCRIPTIONS = {
    OPTIMIZE: "an optimize run folder (from tgpso optimize)",
    COMPARE: "a comparison folder (from tgpso compare)",
    REPRODUCE: "a comparison folder (from tgpso reproduce)",
    LANDSCAPE: "a landscape folder (from tgpso landscape)",
    COURSE: "a folder of optimize runs (a course's gait table)",
    SENSITIVITY: "a sensitivity folder (from tgpso sensitivity)",
    LANDSCAPES: "a folder of landscape folders (from tgpso landscape)",
}
"""Each kind as a user is told it: what it is and which command writes it."""
SENSITIVITY_FILE = "sensitivity.json"
"""A sensitivity folder's record."""

DATA_DIR = "data"
"""A comparison's compact per-run data (what its report is computed from)."""
LANDSCAPE_DIR = "landscape"
"""Where a compare or reproduce folder keeps each terrain's reference landscape."""
LANDSCAPE_FILE = "landscape.json"
EVALUATIONS_FILE = "evaluations.csv.gz"
"""A landscape folder's summary and data file."""


@dataclass(frozen=True)
class RunFolder:
    """An ``optimize`` run folder (also each run of a comparison)."""

    root: Path

    @property
    def config(self) -> Path:
        """The configuration a resume must match, and the versions."""
        return self.root / "config.json"

    @property
    def evaluations(self) -> Path:
        """One row per evaluation, appended and fsynced before each checkpoint."""
        return self.root / "evaluations.csv"

    @property
    def checkpoint(self) -> Path:
        return self.root / "checkpoint.json"

    @property
    def result(self) -> Path:
        """The best evaluation and the history; written last (the run is then finished)."""
        return self.root / "result.json"

    @property
    def timing(self) -> Path:
        return self.root / "timing.json"

    @property
    def finished(self) -> bool:
        return self.result.is_file()


@dataclass(frozen=True)
class CompareFolder:
    """A ``compare`` folder: the grid's metadata, its run folders and their compact data."""

    root: Path

    @property
    def meta(self) -> Path:
        """compare.json: terrains, algorithms, seeds, budget, evaluator settings, versions."""
        return self.root / "compare.json"

    @property
    def runs(self) -> Path:
        return self.root / "runs"

    def run(self, terrain: str, algorithm: str, seed: int) -> RunFolder:
        """The folder of one run of the grid."""
        return RunFolder(self.runs / terrain / algorithm / f"seed{seed}")

    def finished_runs(self) -> list[RunFolder]:
        """Every run folder that holds a result, in path order."""
        return [RunFolder(p.parent) for p in sorted(self.runs.glob("*/*/seed*/result.json"))]

    @property
    def data(self) -> Path:
        return self.root / DATA_DIR

    @property
    def data_evaluations(self) -> Path:
        """data/evaluations.csv.gz: every evaluation of every run, compactly."""
        return self.data / "evaluations.csv.gz"

    @property
    def data_runs(self) -> Path:
        """data/runs.csv: one row per run with its best evaluation."""
        return self.data / "runs.csv"

    @property
    def has_data(self) -> bool:
        return self.data_evaluations.is_file() and self.data_runs.is_file()

    @property
    def timing(self) -> Path:
        return self.root / "timing.json"

    def landscape(self, terrain: str) -> LandscapeFolder:
        """The reference landscape of one terrain kept beside the comparison (if any)."""
        return LandscapeFolder(self.root / LANDSCAPE_DIR / terrain)


@dataclass(frozen=True)
class ReproduceFolder(CompareFolder):
    """A ``reproduce`` folder: a comparison, then each optimum on every terrain."""

    @property
    def cross_terrain(self) -> Path:
        return self.root / "cross_terrain.csv"


@dataclass(frozen=True)
class LandscapeFolder:
    """A ``landscape`` folder: the grid and polish of one terrain."""

    root: Path

    @property
    def config(self) -> Path:
        return self.root / "config.json"

    @property
    def evaluations(self) -> Path:
        return self.root / EVALUATIONS_FILE

    @property
    def checkpoint(self) -> Path:
        return self.root / "checkpoint.json"

    @property
    def summary(self) -> Path:
        """landscape.json; written last (the landscape is then finished)."""
        return self.root / LANDSCAPE_FILE

    @property
    def timing(self) -> Path:
        return self.root / "timing.json"


@dataclass(frozen=True)
class CourseFolder:
    """A folder of optimize run folders (one per terrain), e.g. a gait table's runs."""

    root: Path

    def finished_runs(self) -> list[RunFolder]:
        """Every run folder directly inside that holds a result, in path order."""
        return [RunFolder(p.parent) for p in sorted(self.root.glob("*/result.json"))]


def folder_kind(path: Path) -> str | None:
    """The kind of results folder ``path`` is (one of ``KINDS``), None if none of them (or no
    folder).  Judged by the files present: a folder being written is already of its kind."""
    root = Path(path)
    if not root.is_dir():
        return None
    if CompareFolder(root).meta.is_file():
        return REPRODUCE if ReproduceFolder(root).cross_terrain.is_file() else COMPARE
    run, landscape = RunFolder(root), LandscapeFolder(root)
    if run.result.is_file() or run.evaluations.is_file():
        return OPTIMIZE
    if landscape.summary.is_file() or landscape.evaluations.is_file():
        return LANDSCAPE
    if run.config.is_file():
        return None  # created, nothing written yet: either
    if (root / SENSITIVITY_FILE).is_file():
        return SENSITIVITY
    if CourseFolder(root).finished_runs():
        return COURSE
    if any(LandscapeFolder(d).summary.is_file() for d in sorted(root.iterdir()) if d.is_dir()):
        return LANDSCAPES
    return None


def kind_phrase(*kinds: str) -> str:
    """'an optimize folder', 'a compare or reproduce folder', ..."""
    names = ", ".join(kinds[:-1]) + " or " + kinds[-1] if len(kinds) > 1 else kinds[0]
    return f"{'an' if names[0] in 'aeiou' else 'a'} {names} folder"


def require_kind(path: Path, accepted: Sequence[str], what: str) -> str | None:
    """Refuse a folder of another known kind than ``accepted``, in one line: "DIR is an
    optimize folder; report takes a compare or reproduce folder".  Returns the folder's kind
    (None when it is of no known kind: the caller's own message about what is missing is then
    the useful one)."""
    kind = folder_kind(path)
    if kind is not None and kind not in accepted:
        raise ValueError(f"{path} is {kind_phrase(kind)}; {what} takes "
                         f"{kind_phrase(*accepted)}")
    return kind
