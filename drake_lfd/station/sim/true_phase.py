"""The true phase of a pick, from the simulator's state (sim only; the oracle switcher's input).

What the teacher's sidecars call the phases, measured on the plant: the approach ends when the
blade touches the stack top (the scoop and the stack in contact, `contact_force`); the
slide has done its work once the object rests on the blade (`object_on_blade`: its centre of
mass over the blade's top face, behind the tip). `TruePhaseSensor` is the
LeafSystem the sim station exports as `truth.phase`; no controller reads it but the oracle
ablation's. It also exports the scoop's contact force on the object (`truth.object_contact`):
a blade that comes down on the object's top touches it before the stack, which tells a contact
decided on the object from one decided in the air. `true_phase_labels` turns its log into the phase of each logged frame, as the
sidecars label a demonstration's samples, to score the switcher's belief in closed loop.
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

from drake_lfd.execution.oracle import TOUCH_FORCE
from drake_lfd.robot.rig import BLADE_HALF_WIDTH, BLADE_LENGTH

# Above the blade's top face, the object's centre is at most this high while resting on it, m.
MAX_REST_HEIGHT = 0.08
# The object's centre is this far inside the blade's edges (the tip included) once it rests on it, m.
SUPPORT_MARGIN = 0.01


def contact_force(contact_results, pairs):
    """|contact force| between two bodies (the scoop and the stack, or the object), N: hydroelastic surfaces whose geometry
    pair is in `pairs.geometries` (frozensets of two GeometryIds) and point contacts whose body
    pair is in `pairs.bodies` (frozensets of two BodyIndex)."""
    total = 0.0
    for i in range(contact_results.num_hydroelastic_contacts()):
        info = contact_results.hydroelastic_contact_info(i)
        surface = info.contact_surface()
        if frozenset((surface.id_M(), surface.id_N())) in pairs.geometries:
            total += float(np.linalg.norm(info.F_Ac_W().translational()))
    for i in range(contact_results.num_point_pair_contacts()):
        info = contact_results.point_pair_contact_info(i)
        if frozenset((info.bodyA_index(), info.bodyB_index())) in pairs.bodies:
            total += float(np.linalg.norm(info.contact_force()))
    return total


def object_on_blade(p_TO):
    """The object (centre of mass at p_TO in the tool frame T) rests on the blade: its centre
    is over the blade's top face by at least SUPPORT_MARGIN (so the blade alone carries it
    without tipping: a book wider than the blade and overhanging the tip is lifted so) and no
    higher above it than a resting object's."""
    x, y, z = p_TO
    return bool(-BLADE_LENGTH + SUPPORT_MARGIN <= x <= -SUPPORT_MARGIN and abs(y) <= BLADE_HALF_WIDTH - SUPPORT_MARGIN
                and 0.0 < z < MAX_REST_HEIGHT)


def true_phase_labels(t, contact_force, executed, retry_times=(), touch_force=TOUCH_FORCE):
    """(N,) the true phase 1, 2, 3 of each frame at the logged times t (N,), from the logged
    scoop-stack contact force (N,) and executed primitive (N,) at those times. Per attempt (from
    the start, or a RETRY's onset in `retry_times`, to the next): 1 until the blade first touches
    the stack, 3 from the executed lift's onset on, 2 between. The lift's boundary is the
    commanded onset, as the teacher's sidecars mark a demonstration's (`sliding_end`, the first
    lift's start; a wrench cannot see a lift before it starts): only the touch is the simulator's."""
    t, force, executed = (np.asarray(a, dtype=float) for a in (t, contact_force, executed))
    labels = np.ones(len(t), dtype=np.int64)
    bounds = [-np.inf, *sorted(float(r) for r in retry_times), np.inf]
    for start, end in zip(bounds[:-1], bounds[1:]):
        frames = np.flatnonzero((t >= start) & (t < end))
        touched = force[frames] >= touch_force
        if touched.any():
            labels[frames[np.argmax(touched):]] = 2
        # A retry's first frames may still show the lift it left: the onset follows a frame below 3.
        below = executed[frames] < 3
        lifted = below.any() and (executed[frames[np.argmax(below):]] >= 3).any()
        if lifted:
            after = frames[np.argmax(below):]
            labels[after[np.argmax(executed[after] >= 3):]] = 3
    return labels


class ContactPairs:
    """Two bodies' (the scoop's and the stack's, or the object's) collision geometries and bodies,
    as unordered pairs."""

    def __init__(self, plant, scoop_body, other_body):
        scoop = plant.GetCollisionGeometriesForBody(scoop_body)
        other = plant.GetCollisionGeometriesForBody(other_body)
        self.geometries = {frozenset((a, b)) for a in scoop for b in other}
        self.bodies = {frozenset((scoop_body.index(), other_body.index()))}


class TruePhaseSensor(LeafSystem):
    """The true phase's evidence from the plant (module doc).

    Input ports:
      contact_results (abstract ContactResults): the plant's.
      body_poses (abstract list of RigidTransform): the plant's, by BodyIndex.
    Output ports:
      truth.phase (2): [the scoop-stack contact force, N; 1 if the object rests on the blade].
      truth.object_contact (1): the scoop-object contact force, N (0 without an object).
    """

    def __init__(self, plant, scoop_body, stack_body, tool_frame, object_body=None):
        super().__init__()
        self._pairs = ContactPairs(plant, scoop_body, stack_body)
        self._tool_body = tool_frame.body().index()
        self._X_BT = tool_frame.GetFixedPoseInBodyFrame()
        self._object = None if object_body is None else object_body.index()
        self._object_pairs = None if object_body is None else ContactPairs(plant, scoop_body, object_body)
        self._contacts = self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
        self._poses = self.DeclareAbstractInputPort("body_poses", plant.get_body_poses_output_port().Allocate())
        self.DeclareVectorOutputPort("truth.phase", 2, self._calc)
        self.DeclareVectorOutputPort("truth.object_contact", 1, self._calc_object_contact)

    def _calc(self, context, output):
        force = contact_force(self._contacts.Eval(context), self._pairs)
        on_blade = 0.0
        if self._object is not None:
            poses = self._poses.Eval(context)
            X_WT = poses[int(self._tool_body)] @ self._X_BT
            on_blade = float(object_on_blade(X_WT.inverse() @ poses[int(self._object)].translation()))
        output.SetFromVector([force, on_blade])

    def _calc_object_contact(self, context, output):
        force = 0.0 if self._object_pairs is None else contact_force(self._contacts.Eval(context), self._object_pairs)
        output.SetAtIndex(0, force)
