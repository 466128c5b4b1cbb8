"""The task is physically possible in our model: a scripted slide-and-lift picks every object."""

import numpy as np
import pytest

from drake_lfd.demos.scripted import run_scripted_scoop
from drake_lfd.robot.rig import TOOL_MASS
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.scenario import OBJECTS

from .conftest import quiet_scenario

G = 9.81


@pytest.mark.parametrize("object_name", OBJECTS)
def test_scripted_slide_and_lift_picks_the_object(object_name):
    run = run_scripted_scoop(quiet_scenario(object_name))
    assert run.result.success, run.result
    assert run.result.lift_height > 0.08
    # Held still at the end, the sensor carries the tool and the object: |F| = (m_tool + m) g.
    holding = run.wrench_t > run.plan.phases["end"] - 0.3
    force = np.linalg.norm(run.wrench[holding, :3], axis=1).mean()
    assert force == pytest.approx((TOOL_MASS + OBJECT_SPECS[object_name].mass) * G, rel=0.01)
