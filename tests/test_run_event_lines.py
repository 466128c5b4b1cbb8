"""What `simulate` and `hardware run` print of a run: the supervisor's events and the diff IK's
failed steps, in time order."""

from drake_lfd.app.run_loop import Run, event_lines


def test_event_lines_merge_the_supervisors_events_and_the_diff_iks_failures_in_time_order():
    run = Run("lift complete", 1, [(4.664, "RETRY", "slide failed"), (11.264, "RUN", "retry 1")], 3, 20.0, 30.0, {},
              diff_ik_failures=[(8.27, "stuck"), (16.31, "no solution")])
    assert event_lines(run) == ["    4.66 s  RETRY slide failed",
                                "    8.27 s  diff IK: stuck",
                                "   11.26 s  RUN   retry 1",
                                "   16.31 s  diff IK: no solution (the last velocity braked)"]
