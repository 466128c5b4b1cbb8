"""drake_lfd.robot.rig (numpy, for the pure layers) agrees with the SDF models it restates."""

import numpy as np
import pytest

from drake_lfd.robot import rig
from drake_lfd.robot.robot_model import SENSOR_FRAME, TOOL_FRAME, make_controller_plant


def test_rig_frames_and_tool_mass_match_the_models():
    plant = make_controller_plant()
    context = plant.CreateDefaultContext()
    F = plant.GetFrameByName("panda_link8")
    S = plant.GetFrameByName(SENSOR_FRAME)
    T = plant.GetFrameByName(TOOL_FRAME)
    np.testing.assert_allclose(plant.CalcRelativeTransform(context, F, S).GetAsMatrix4(), rig.X_FS, atol=1e-12)
    np.testing.assert_allclose(plant.CalcRelativeTransform(context, S, T).GetAsMatrix4(), rig.X_ST, atol=1e-12)
    np.testing.assert_allclose(rig.X_FT, rig.X_FS @ rig.X_ST)
    tool = [plant.GetBodyByName("scoop_base"), plant.GetBodyByName("scoop_fingers")]
    instances = [b.model_instance() for b in tool]
    assert rig.TOOL_MASS == pytest.approx(sum(b.default_mass() for b in tool), rel=1e-12)
    p_WScm = plant.CalcCenterOfMassPositionInWorld(context, list(set(instances)))
    X_WS = plant.CalcRelativeTransform(context, plant.world_frame(), S)
    np.testing.assert_allclose(X_WS.inverse().multiply(p_WScm), rig.p_SGcm_S, atol=1e-6)
    M_SSo_S = plant.CalcSpatialInertia(context, S, [b.index() for b in tool])
    I_SGcm_S = M_SSo_S.Shift(M_SSo_S.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
    np.testing.assert_allclose(I_SGcm_S, rig.I_SGcm_S, atol=1e-9)
