"""The scenario's physical fields change the MultibodyPlant: the object's mass, every contact's
friction, the stack's hydroelastic modulus; read back from the plant and seen in the motion."""

import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.multibody.math import SpatialVelocity

from drake_lfd.errors import ScenarioError
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.sim.station import build_sim_station, holding_simulator

from .conftest import quiet_scenario

G = 9.81
MU_OBJECT_STACK = 0.5  # paper (book) on the stack: both 0.5 in the SDF files, combined 0.5


def _plant(station):
    return station.GetSubsystemByName("plant"), station.GetSubsystemByName("scene_graph").model_inspector()


def _proximity(plant, inspector, body_name):
    return [inspector.GetProximityProperties(g) for g in inspector.GetAllGeometryIds(Role.kProximity)
            if plant.GetBodyFromFrameId(inspector.GetFrameId(g)).name() == body_name]


def test_mass_friction_and_stiffness_scales_read_back_from_the_plant():
    nominal = build_sim_station(quiet_scenario("book"))
    scaled = build_sim_station(quiet_scenario("book", object_mass_scale=1.5, friction_scale=0.7,
                                              stack_stiffness_scale=0.3))
    (plant0, inspector0), (plant1, inspector1) = _plant(nominal), _plant(scaled)
    book0, book1 = plant0.GetBodyByName("book"), plant1.GetBodyByName("book")
    assert book0.default_mass() == pytest.approx(OBJECT_SPECS["book"].mass)
    assert book1.default_mass() == pytest.approx(1.5 * OBJECT_SPECS["book"].mass)
    np.testing.assert_allclose(book1.default_rotational_inertia().CopyToFullMatrix3(),
                               1.5 * book0.default_rotational_inertia().CopyToFullMatrix3())
    for body in ("book", "box_stack", "blade", "table"):
        body = "scoop_base" if body == "blade" else body
        for p0, p1 in zip(_proximity(plant0, inspector0, body), _proximity(plant1, inspector1, body)):
            mu0, mu1 = (p.GetProperty("material", "coulomb_friction") for p in (p0, p1))
            assert mu1.static_friction() == pytest.approx(0.7 * mu0.static_friction())
            assert mu1.dynamic_friction() == pytest.approx(0.7 * mu0.dynamic_friction())
    stack0, stack1 = _proximity(plant0, inspector0, "box_stack"), _proximity(plant1, inspector1, "box_stack")
    assert len(stack0) == 3
    for p0, p1 in zip(stack0, stack1):
        assert p1.GetProperty("hydroelastic", "hydroelastic_modulus") == pytest.approx(
            0.3 * p0.GetProperty("hydroelastic", "hydroelastic_modulus"))
    # Only the stack's modulus: the book's and the table's are unchanged.
    for body in ("book", "table"):
        for p0, p1 in zip(_proximity(plant0, inspector0, body), _proximity(plant1, inspector1, body)):
            assert p1.GetProperty("hydroelastic", "hydroelastic_modulus") == p0.GetProperty(
                "hydroelastic", "hydroelastic_modulus")


def _settled_book(scenario, settle=0.1):
    """(simulator, plant, plant context, book body) with the book at rest on the stack."""
    station = build_sim_station(scenario)
    simulator = holding_simulator(station, Q_SCOOP_READY)
    plant = station.GetSubsystemByName("plant")
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    simulator.AdvanceTo(settle)
    return simulator, plant, context, plant.GetBodyByName("book")


def test_friction_scale_scales_the_sliding_distance():
    # A book pushed at v along the stack slides v^2 / (2 mu g) before it stops (Coulomb).
    v, distances = 0.2, {}
    for scale in (1.0, 0.6):
        simulator, plant, context, book = _settled_book(quiet_scenario("book", friction_scale=scale))
        x0 = book.EvalPoseInWorld(context).translation()[0]
        plant.SetFreeBodySpatialVelocity(context, book, SpatialVelocity(np.zeros(3), [v, 0, 0]))
        simulator.AdvanceTo(0.3)  # stopped after 0.07 s at the lower friction
        assert abs(book.EvalSpatialVelocityInWorld(context).translational()[0]) < 1e-6
        distances[scale] = book.EvalPoseInWorld(context).translation()[0] - x0
        # 5 %: the discrete solver's regularized friction and the start from rest of the contact.
        assert distances[scale] == pytest.approx(v ** 2 / (2 * MU_OBJECT_STACK * scale * G), rel=0.05)
    assert distances[0.6] / distances[1.0] == pytest.approx(1 / 0.6, rel=0.02)


def test_a_softer_stack_lets_the_book_sink_deeper():
    heights = {}
    for scale in (1.0, 0.01):
        _, _, context, book = _settled_book(quiet_scenario("book", stack_stiffness_scale=scale), settle=0.3)
        heights[scale] = book.EvalPoseInWorld(context).translation()[2]
    assert heights[0.01] < heights[1.0] - 1e-6, heights


@pytest.mark.parametrize("field, value", [("object_mass_scale", 0.0), ("friction_scale", -1.0),
                                          ("stack_stiffness_scale", 0.0)])
def test_a_scale_that_is_not_positive_is_a_named_error(field, value):
    with pytest.raises(ScenarioError, match=f"{field} must be > 0"):
        quiet_scenario("book", **{field: value}).validate(where="s.yaml")
