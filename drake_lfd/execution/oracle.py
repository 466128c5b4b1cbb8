"""The oracle switcher's decisions: the primitives switched on the true phase (the simulator's
ground truth, station/sim/true_phase.py), an upper bound on what any switcher could do with the
rest of the controller as it is. Pure Python; `systems.oracle_switcher.OracleSwitcher` is its
LeafSystem. Sim only: a robot has no such input.

Every step, `oracle_step`:
- a supervisor RETRY (its onset) restarts primitive 1, open, and holds it for `lockout_s` (the
  scoop is backing off: what it touches then is not the contact), as the learned switcher does;
- 1 -> 2 once the blade touches the stack top (a contact force of at least `touch_force` N);
- in 2, the fingers close once the whole object rests on the blade, and the lift starts
  `close_lead_s` later (the learned switcher closes that long before the lift it expects).
"""

import math
from typing import NamedTuple

from drake_lfd.execution.sequencer import SupervisorMode

# A scoop-stack contact force this large is a touch (hydroelastic contact has no threshold of
# its own: a grazing surface carries millinewtons), N.
TOUCH_FORCE = 0.5


class OracleRules(NamedTuple):
    """touch_force (N); close_lead_s (s): from the fingers' closing to the lift; lockout_s (s):
    after a retry's onset, primitive 1 is held."""
    touch_force: float = TOUCH_FORCE
    close_lead_s: float = 0.5
    lockout_s: float = 1.2


class OracleState(NamedTuple):
    """decided: primitive 1..3; closing: the fingers close; closing_since (s, nan: not closing);
    last_mode: the SupervisorMode at the last step; hold_until (s): primitive 1 held until then."""
    decided: int = 1
    closing: bool = False
    closing_since: float = math.nan
    last_mode: int = SupervisorMode.RUN
    hold_until: float = -math.inf


def oracle_step(rules, state, time, contact_force, object_on_blade, mode=SupervisorMode.RUN):
    """One step at `time` (s) on the true phase's evidence -> the next OracleState (module doc)."""
    mode = int(mode)
    if mode == SupervisorMode.RETRY and state.last_mode != SupervisorMode.RETRY:
        return OracleState(1, False, math.nan, mode, time + rules.lockout_s)
    if time < state.hold_until:
        return state._replace(last_mode=mode)
    decided, closing, since = state.decided, state.closing, state.closing_since
    if decided == 1 and contact_force >= rules.touch_force:
        decided = 2
    if decided == 2 and not closing and object_on_blade:
        closing, since = True, time
    if decided == 2 and closing and time - since >= rules.close_lead_s:
        decided = 3
    return OracleState(decided, closing, since, mode, state.hold_until)
