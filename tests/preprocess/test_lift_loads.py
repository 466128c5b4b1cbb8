"""The lift's load per recording: the object's weight on the blade, read as the supervisor does."""

import dataclasses as dc

import pytest

from drake_lfd.errors import DemoFormatError
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.lift_loads import empty_lift_loads, lift_load, lift_start
from drake_lfd.preprocess.pipeline import condition
from drake_lfd.preprocess.synthetic import synthetic_demonstration

CONFIG = PreprocessConfig(compensate_tool_inertia=False)  # the synthetic sensor reads no inertial load


def test_the_load_is_the_objects_weight_on_the_blade():
    # The synthetic lift: the stack's reaction gives way to the object's weight along -z_T.
    demo = synthetic_demonstration(object_weight=2.5, noise_std=0.01)
    c = condition(demo, CONFIG)
    start = lift_start(c)
    assert start == demo.sidecar["phases"]["sliding_end"]
    assert lift_load(c, start, CONFIG) == pytest.approx(2.5, abs=0.05)


def test_without_a_sidecar_the_lift_event_is_the_start_and_a_short_recording_is_refused():
    demo = dc.replace(synthetic_demonstration(), sidecar=None)
    c = condition(demo, CONFIG)
    with pytest.raises(DemoFormatError, match="expected phases.sliding_end"):
        lift_start(c)
    assert lift_start(c, 123.0) == 123.0
    with pytest.raises(DemoFormatError, match="before 0.5 s into its lift"):
        lift_load(c, c.t[-1] - 0.1, CONFIG)


def test_an_empty_lift_recording_must_be_a_failed_attempt():
    demo = synthetic_demonstration(object_weight=0.0, noise_std=0.01)
    failed = dc.replace(demo, sidecar={**demo.sidecar, "success": False})
    loads, dropped = empty_lift_loads([condition(failed, CONFIG)], CONFIG)
    assert loads.shape == (1,) and abs(loads[0]) < 0.05 and dropped == []
    with pytest.raises(DemoFormatError, match="expected 'success': false"):
        empty_lift_loads([condition(demo, CONFIG)], CONFIG)


def test_a_dropped_object_is_not_an_empty_lift():
    # The object rode the blade when the supervisor judges, and fell later: its load says loaded.
    carried = synthetic_demonstration(object_weight=2.5, noise_std=0.01)
    dropped = dc.replace(carried, source={**carried.source, "name": "dropped_01"},
                         sidecar={**carried.sidecar, "success": False, "failure": "dropped"})
    empty = synthetic_demonstration(object_weight=0.0, noise_std=0.01)
    empty = dc.replace(empty, sidecar={**empty.sidecar, "success": False, "failure": "empty lift"})
    loads, skipped = empty_lift_loads([condition(dropped, CONFIG), condition(empty, CONFIG)], CONFIG)
    assert loads.shape == (1,) and abs(loads[0]) < 0.05 and skipped == ["dropped_01"]
    wrong = dc.replace(empty, sidecar={**empty.sidecar, "failure": "fell over"})
    with pytest.raises(DemoFormatError, match="field 'failure': expected 'empty lift' or 'dropped'"):
        empty_lift_loads([condition(wrong, CONFIG)], CONFIG)
