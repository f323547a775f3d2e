"""The robot-estimate sets come from the data file their calibration writes, unchanged."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

from tgpso.terrain.estimate_thresholds import (
    ESTIMATE_CALIBRATIONS,
    agrees_at_stored_digits,
    estimate_calibrations_text,
    estimate_thresholds_path,
    read_estimate_calibrations,
    round_significant,
)
from tgpso.terrain.threshold_sets import THRESHOLD_SETS, Classifies

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

RAW = tomllib.loads(estimate_thresholds_path().read_text(encoding="utf-8"))


def test_the_registry_holds_the_data_files_values() -> None:
    estimate = {n: s for n, s in THRESHOLD_SETS.items() if s.classifies is Classifies.ESTIMATE}
    assert set(estimate) == set(RAW) - {"format"} == {"estimate-table1", "estimate-soil"}
    for name, s in estimate.items():
        assert (s.thresholds.sand_m, s.thresholds.clay_m, s.thresholds.source) == (
            RAW[name]["sand_m"], RAW[name]["clay_m"], RAW[name]["source"])


def test_the_file_holds_the_geometric_means_of_its_references() -> None:
    for record in (RAW["estimate-table1"], RAW["estimate-soil"]):
        ref = record["reference_estimate_m"]
        assert record["sand_m"] == math.sqrt(ref["rock"] * ref["sand"])
        assert record["clay_m"] == math.sqrt(ref["sand"] * ref["clay"])
    # the values the course's documentation quotes (mm)
    assert f"{RAW['estimate-table1']['sand_m'] * 1e3:.4f}" == "0.0282"
    assert f"{RAW['estimate-soil']['clay_m'] * 1e3:.1f}" == "51.0"


def test_the_file_is_what_the_writer_writes() -> None:
    text = estimate_thresholds_path().read_text(encoding="utf-8")
    assert estimate_calibrations_text(list(ESTIMATE_CALIBRATIONS.values())) == text


def test_a_hand_edited_value_is_refused_in_one_line(tmp_path: Path) -> None:
    path = tmp_path / "e.toml"
    text = estimate_thresholds_path().read_text(encoding="utf-8")
    sand = repr(RAW["estimate-soil"]["sand_m"])
    path.write_text(text.replace(f"sand_m = {sand}", "sand_m = 0.00064"), encoding="utf-8")
    with pytest.raises(ValueError, match="geometric means") as err:
        read_estimate_calibrations(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)
    path.write_text(text.replace("format = 1", "format = 9"), encoding="utf-8")
    with pytest.raises(ValueError, match="unsupported format 9"):
        read_estimate_calibrations(path)


@pytest.mark.parametrize(("stored", "measured", "agrees"), [
    (1.8599e-05, 1.859920494775535e-05, True), (1.17539e-01, 0.1175394769745106, True),
    (2.2115e-02, 0.02211452430319316, True), (1.8599e-05, 1.8601e-05, False),
    (1.17539e-01, 0.11754, False), (4.2688e-05, 4.26875e-05, True)])
def test_a_measurement_agrees_at_the_digits_the_file_is_written_with(
        stored: float, measured: float, agrees: bool) -> None:
    assert agrees_at_stored_digits(stored, measured) is agrees


def test_round_significant() -> None:
    assert round_significant(0.1175394769745106) == 0.11754
    assert round_significant(1.859920494775535e-05, 3) == 1.86e-05
