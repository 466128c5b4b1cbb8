"""A scripted (not learned) slide-and-lift of one object, judged by ground truth.

    python examples/scripted_scoop.py wooden_block
"""

import sys

from drake_lfd.demos.scripted import run_scripted_scoop
from drake_lfd.station.scenario import default_scenario_path, load_scenario

object_name = sys.argv[1] if len(sys.argv) > 1 else "book"
run = run_scripted_scoop(load_scenario(default_scenario_path(object_name)))
print(f"{object_name}: {run.result.reason}; lifted {run.result.lift_height * 100:.1f} cm; "
      f"true phases {run.plan.phases}")
