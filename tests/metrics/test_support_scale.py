"""The support margin's normalisation follows the gait family's support scale."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from tgpso.metrics.summary import compute_metrics
from tgpso.robot import DEFAULT_ROBOT
from tgpso.signals import Signals


def test_the_margin_is_divided_by_the_scale_it_is_given(
        make_signals: Callable[..., Signals]) -> None:
    signals = make_signals(500)
    # all six feet stand evenly about a still COM: the centre's margin in the hexagon
    default = compute_metrics(signals, (0.0, 0.5))
    inradius = DEFAULT_ROBOT.tripod_inradius_m()
    hexagon = DEFAULT_ROBOT.nominal_support_margin_m(range(6))
    assert hexagon > inradius
    assert default.support_margin == 1.0  # clipped: the hexagon holds it beyond the scale
    wide = compute_metrics(signals, (0.0, 0.5), support_scale_m=2 * hexagon)
    assert wide.support_margin == pytest.approx(0.5, rel=1e-9)
    with pytest.raises(ValueError, match="scale must be positive"):
        compute_metrics(signals, (0.0, 0.5), support_scale_m=0.0)


def test_the_nominal_margin_of_a_tripod_is_its_inradius() -> None:
    for legs in ((0, 2, 4), (1, 3, 5)):
        assert DEFAULT_ROBOT.nominal_support_margin_m(legs) == pytest.approx(
            DEFAULT_ROBOT.tripod_inradius_m(), rel=1e-12)
    with pytest.raises(ValueError, match="three legs"):
        DEFAULT_ROBOT.nominal_support_margin_m((0, 3))
