"""`tgpso report RESULTS_DIR --out DIR`: every table, figure and sentence of a results folder's
report, recomputed from its compact per-run data (compare.json, data/, cross_terrain.csv)."""

from __future__ import annotations

import argparse
from pathlib import Path

from tgpso.cli.common import UsageError
from tgpso.cli.outputs import check_out_file, check_out_folder

TAKES = "report takes a folder written by tgpso compare or reproduce (with compare.json)"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report", help="recompute a results folder's tables, figures and report",
        description="Recompute every table, figure and sentence of a compare or reproduce "
        "results folder's report from its data alone.")
    p.add_argument("results", type=Path, metavar="RESULTS_DIR",
                   help="a folder written by tgpso reproduce or compare (holding data/)")
    p.add_argument("--out", type=Path, default=None,
                   help="where to write the report (default: RESULTS_DIR itself)")
    p.add_argument("--findings", type=Path, default=None, metavar="FILE",
                   help="also copy the report's findings into FILE's block for RESULTS_DIR "
                        "(docs/FINDINGS.md)")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from tgpso.analysis import write_report
    from tgpso.optim import MissingDependencyError

    _refuse_other_folders(args.results)
    _refuse_unfinished(args.results)
    check_out_folder(args.results if args.out is None else args.out, "--out")
    if args.findings is not None:
        _check_findings(args.findings, args.results)
    try:
        written = write_report(args.results, args.out)
    except MissingDependencyError as exc:
        raise UsageError(str(exc)) from None
    print(f"report: {written['report']}")
    if args.findings is not None:
        _sync_findings(args.findings, args.results, Path(written["report"]))
        print(f"findings: {args.findings}")
    return 0


def _refuse_other_folders(root: Path) -> None:
    """Only a comparison has a report: name what ``root`` is instead, and what report takes."""
    if not root.exists():
        raise UsageError(f"RESULTS_DIR: {root} does not exist; {TAKES}")
    if not root.is_dir():
        raise UsageError(f"RESULTS_DIR: {root} is a file, not a folder; {TAKES}")
    from tgpso.results.layout import COMPARE, DESCRIPTIONS, REPRODUCE, folder_kind

    kind = folder_kind(root)
    if kind is None:
        raise UsageError(f"RESULTS_DIR: {root} is not a results folder; {TAKES}")
    if kind not in (COMPARE, REPRODUCE):
        raise UsageError(f"RESULTS_DIR: {root} is {DESCRIPTIONS[kind]}; {TAKES}")


def _check_findings(doc_path: Path, results: Path) -> None:
    """Before any work: the findings document exists and has a block for ``results``."""
    from tgpso.analysis.report.findings_doc import blocks

    check_out_file(doc_path, "--findings")
    key = results.as_posix().rstrip("/")
    try:
        doc = doc_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"--findings {doc_path}: {exc.strerror or exc}") from None
    if key not in blocks(doc):
        raise UsageError(f"--findings {doc_path} has no block for {key} (a line "
                         f"'<!-- findings of {key}: begin -->' and its end line)")


def _sync_findings(doc_path: Path, results: Path, report_path: Path) -> None:
    from tgpso.analysis.report.findings_doc import findings_section, sync_findings

    try:
        doc = doc_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"--findings {doc_path}: {exc.strerror or exc}") from None
    section = findings_section(report_path.read_text(encoding="utf-8"))
    doc_path.write_text(sync_findings(doc, results.as_posix().rstrip("/"), section),
                        encoding="utf-8")


def _refuse_unfinished(root: Path) -> None:
    """A comparison whose runs are not all finished has no data/ yet: say how far it got."""
    from tgpso.results.files import read_json_object
    from tgpso.results.layout import CompareFolder

    folder = CompareFolder(root)
    if folder.data.is_dir() or not folder.runs.is_dir():
        return
    try:
        meta = read_json_object(folder.meta)
        total = len(meta["terrains"]) * len(meta["algorithms"]) * len(meta["seeds"])
    except (ValueError, KeyError, TypeError):
        return  # not a comparison we can count: the data loader's own error follows
    done = sum(1 for _ in folder.runs.glob("*/*/seed*/result.json"))
    if done < total:
        raise UsageError(f"{root} is a comparison still running or interrupted ({done} of "
                         f"{total} runs finished; its data/ is written when all are): finish "
                         "it with the command that started it and --resume")
