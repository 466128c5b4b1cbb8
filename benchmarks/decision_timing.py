"""When the executed switches came against the simulator's true phase, per campaign
(drake_lfd/analysis/switch_timing.py says which episodes each column compares).

    python benchmarks/decision_timing.py benchmarks/results/standard_seed0_100 [FOLDER ...]

From each campaign's results file (results.json, or the older episodes.json): the contact
decision after the blade's first touch (ms: median, range and 95th percentile over the
decisions that came after it, how many within 30 ms of all compared, how many before the touch
and how many of those once the blade had touched the object: "-" for campaigns made before that
was logged; then how long after that touch they came), the
lift after the object came to rest on the blade (s; the learned slide plays its remainder first;
how many lifted before), how many episodes the contact force guard held back, and the switcher's
belief against the true phase on every logged frame (pooled accuracy, the worst episode's; then
each campaign's frames by true phase and decoded primitive, and where the wrong ones are: the
episodes picked at the first attempt against the retried ones, and of the first attempts' the
lift believed early and the contact believed late), and the decided primitive's frames so (the
switcher's learned thresholds on that belief; campaigns made before it was logged have none).
"""

import json
import sys
from pathlib import Path

from drake_lfd.analysis.campaign_report import campaign_results_file
from drake_lfd.analysis.switch_timing import (TIMING_HEADER, frame_error_lines, frame_errors, on_object_line, switch_timing,
                                              timing_row)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    lines, confusions = [TIMING_HEADER], []
    for folder in map(Path, argv):
        episodes = json.loads(campaign_results_file(folder).read_text())["episodes"]
        timing = switch_timing(episodes)
        if timing is not None:
            lines.append(timing_row(folder.name, timing))
            if on_object_line(folder.name, timing):
                confusions.append("\n" + on_object_line(folder.name, timing))
        if timing is not None and timing.confusion is not None:
            confusions.append(f"\n{folder.name}: frames by true phase (rows 1-3) and decoded primitive (columns 1-3)\n"
                              + "\n".join("  " + " ".join(f"{n:7d}" for n in row) for row in timing.confusion)
                              + "\n" + "\n".join(frame_error_lines(frame_errors(episodes))))
        if timing is not None and timing.decision_confusion is not None:
            confusions.append(f"\n{folder.name}: frames by true phase (rows 1-3) and the decided primitive (columns 1-3)\n"
                              + "\n".join("  " + " ".join(f"{n:7d}" for n in row) for row in timing.decision_confusion))
    print("\n".join(lines + confusions))
    return 0


if __name__ == "__main__":
    sys.exit(main())
