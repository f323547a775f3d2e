"""What a controller is handed: the sensed traces of the record, and a clear error for truth."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pytest

from tgpso.signals import PRIVILEGED_CHANNELS, SENSED_CHANNELS, Signals
from tgpso.sim.sensed import PrivilegedTraceError, SensedSignals, SensedSoFar, granted_channels


def _noisy(make_signals: Callable[..., Signals], n: int, seed: int) -> Signals:
    """A record whose every trace is distinct random numbers."""
    rng = np.random.default_rng(seed)
    s = make_signals(n_steps=n)
    return dataclasses.replace(s, **{name: rng.normal(size=getattr(s, name).shape)
                                     for name in (*SENSED_CHANNELS, *PRIVILEGED_CHANNELS)})


def test_a_view_gives_the_sensed_traces_and_names_a_privileged_one(
        make_signals: Callable[..., Signals]) -> None:
    s = _noisy(make_signals, 20, 0)
    view = SensedSignals(s)
    for name in SENSED_CHANNELS:
        assert getattr(view, name) is getattr(s, name)
    assert view.granted == frozenset(SENSED_CHANNELS)
    for name in PRIVILEGED_CHANNELS:
        with pytest.raises(PrivilegedTraceError, match=f"{name} is privileged"):
            getattr(view, name)
        with pytest.raises(PrivilegedTraceError, match="privileged_channels"):
            view.trace(name)
        assert not hasattr(view, name)
    with pytest.raises(AttributeError, match="no trace 'speed'"):
        view.speed  # noqa: B018
    # the view holds no reference to the record or its truth: nothing to reach it through
    held = [getattr(view, slot) for slot in SensedSignals.__slots__]
    assert not any(v is s for v in held)
    truth = {id(getattr(s, name)) for name in PRIVILEGED_CHANNELS}
    assert not truth & {id(a) for a in view._traces.values()}


def test_a_granted_trace_is_given_and_only_that_one(make_signals: Callable[..., Signals]) -> None:
    s = _noisy(make_signals, 8, 1)
    view = SensedSignals(s, granted_channels({"ground_height_m"}))
    np.testing.assert_array_equal(view.ground_height_m, s.ground_height_m)
    with pytest.raises(PrivilegedTraceError, match="foot_pos_m"):
        view.foot_pos_m  # noqa: B018
    with pytest.raises(ValueError, match="no trace speed_mps"):
        granted_channels({"speed_mps"})


def test_select_and_concat_are_the_records(make_signals: Callable[..., Signals]) -> None:
    a, b = _noisy(make_signals, 12, 2), _noisy(make_signals, 7, 3)
    b = dataclasses.replace(b, time_s=b.time_s + 12 * b.dt_s)
    joined = SensedSignals.concat([SensedSignals(a).select(slice(-5, None)), SensedSignals(b)])
    truth = Signals.concat([a.select(slice(-5, None)), b])
    assert joined.n_steps == truth.n_steps == 12
    np.testing.assert_array_equal(joined.time_s, truth.time_s)
    for name in SENSED_CHANNELS:
        np.testing.assert_array_equal(joined.trace(name), getattr(truth, name))
    with pytest.raises(PrivilegedTraceError):
        joined.com_pos_m  # noqa: B018
    with pytest.raises(ValueError, match="differ in grant"):
        SensedSignals.concat([SensedSignals(a), SensedSignals(b, granted_channels({"com_pos_m"}))])


def test_the_record_so_far_is_sensed_only(make_signals: Callable[..., Signals]) -> None:
    so_far = SensedSoFar()
    assert so_far.latest is None and so_far.whole() is None and so_far.n_intervals == 0
    s = _noisy(make_signals, 10, 4)
    so_far.append(s.select(slice(0, 6)))
    so_far.append(s.select(slice(6, None)))
    whole = so_far.whole()
    assert whole is not None and whole.n_steps == 10 and so_far.n_intervals == 2
    np.testing.assert_array_equal(whole.foot_force_n, s.foot_force_n)
    with pytest.raises(PrivilegedTraceError, match="ground_height_m"):
        whole.ground_height_m  # noqa: B018
