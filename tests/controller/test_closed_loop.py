"""The learned controller against the simulated station, through the contract only."""

import dataclasses as dc
import json
import re
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder

from drake_lfd.app.ablations import ablated_options
from drake_lfd.app.controller import (CONTROLLER_COMMANDS, CONTROLLER_INPUTS, ControllerOptions, build_controller,
                                      connect, nominal_contact_pose)
from drake_lfd.app.run_loop import run_summary
from drake_lfd.app.sim_driver import SimDriver, build_episode_diagram, run_episode
from drake_lfd.errors import ConfigError
from drake_lfd.execution.oracle import TOUCH_FORCE
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.hardware.config import HardwareConfig
from drake_lfd.station.hardware.station import build_hardware_station
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario


def test_the_controller_reads_only_the_contract(shipped_skill):
    scenario = load_scenario(default_scenario_path("book"))
    diagram, controller, _, _ = build_episode_diagram(scenario, shipped_skill)
    inputs = {controller.get_input_port(i).get_name() for i in range(controller.num_input_ports())}
    assert inputs == set(CONTROLLER_INPUTS)
    station = diagram.GetSubsystemByName("station")
    feeding = {}
    for (dst, dst_port), (src, src_port) in diagram.connection_map().items():
        if dst is controller:
            feeding[controller.get_input_port(dst_port).get_name()] = (src, src.get_output_port(src_port).get_name())
        if src is controller and dst is station:
            assert controller.get_output_port(src_port).get_name() in CONTROLLER_COMMANDS
    assert feeding == {name: (station, name) for name in CONTROLLER_INPUTS}  # never truth.*


def test_every_controller_event_is_on_the_command_grid(shipped_skill):
    # The shipped skill's recorded period reads 0.00999999 s; the controller's steps must not
    # take it as it is: off the plant's 1 ms grid, each of their events is a simulator step of
    # its own (and drifts 9.5 ns a cycle). Here: one 1 ms step per tick, give or take the
    # steps that floating point puts an ulp apart (offset + k * period vs m * time_step).
    from pydrake.systems.analysis import Simulator
    from drake_lfd.app.controller import initialize_controller

    assert shipped_skill.sample_period != 0.01
    scenario = load_scenario(default_scenario_path("book"))
    diagram, controller, _, q_initial = build_episode_diagram(scenario, shipped_skill)
    for name in ("pose_source", "supervisor", "tool_acceleration", "tracking_lag"):
        event = controller.GetSubsystemByName(name).GetUniquePeriodicDiscreteUpdateAttribute()
        assert event.period_sec() == 10 * scenario.time_step, name
    switcher = controller.GetSubsystemByName("switcher")   # two events: the sense, then the decision
    assert switcher.period == 10 * scenario.time_step and switcher.decide_delay == scenario.time_step
    simulator = Simulator(diagram)
    initialize_controller(controller, simulator.get_mutable_context(), q_initial)
    stamps = []
    simulator.set_monitor(lambda context: stamps.append(context.get_time()))
    simulator.AdvanceTo(0.5)
    apart = np.diff(stamps)
    assert np.all((apart < 1e-12) | (np.abs(apart - scenario.time_step) < 1e-12))
    assert np.count_nonzero(apart < 1e-12) <= 0.1 * len(apart)


def test_the_learned_skill_picks_the_book(shipped_skill):
    episode = run_episode(load_scenario(default_scenario_path("book")), shipped_skill)
    assert episode.result.success, (episode.result, episode.events)
    assert episode.retries == 0 and not episode.stopped
    # The supervisor judged the lift from the wrench alone: the book's weight, within 25 %.
    judged = [reason for _, _, reason in episode.events if "carries a load" in reason]
    assert len(judged) == 1, episode.events
    load_N = float(re.search(r"load: ([-0-9.]+) N", judged[0]).group(1))
    assert load_N == pytest.approx(OBJECT_SPECS["book"].mass * 9.81, rel=0.25)
    # The learned decisions drive the skill: the executed primitive is the switcher's decided
    # one at every logged sample (both update in the same 10 ms cycle; the log samples at its
    # start, so the executed one may trail by that one cycle), except that a lift decided before
    # the slide's learned end first plays the slide's rest (the sequencer's `lead`).
    t, executed = episode.logs["primitive"]
    t_sensed, decided = episode.logs["primitive_sensed"]
    assert np.array_equal(t, t_sensed)
    executed, decided = executed[:, 0], decided[:, 0]
    lagging = executed != decided
    one_cycle = executed[lagging] == decided[np.flatnonzero(lagging) - 1]
    lead = (executed[lagging] == 2) & (decided[lagging] == 3)
    assert np.all(one_cycle | lead) and list(np.unique(executed)) == [1, 2, 3]
    assert np.count_nonzero(executed[lagging] == 1) <= 1  # contact: one cycle at most
    slide_s = float(shipped_skill.primitive_durations[1])
    assert t[np.argmax(executed >= 3)] <= t[np.argmax(executed >= 2)] + slide_s + 0.01
    # Against the true phase (the simulator's, which the controller never reads): contact is
    # decided after the blade's touch, never before, and the lift once the book rests on the
    # blade. Here the blade bounces off the stack at the first touch (2.05 s) and lands again
    # 0.1 s later: the model decides 0.18 s after the first touch, 0.07 s after the second
    # (the campaigns' statistics of this delay: README, "The switches against the true phase").
    touch, rests = true_phase_times(episode)
    assert 0.0 <= t_sensed[np.argmax(decided >= 2)] - touch <= 0.2
    assert t_sensed[np.argmax(decided >= 3)] > rests
    # The run kept the arm safe, by its own logs.
    safety = run_summary(episode)
    assert safety["stopped_safely"] and safety["logs_complete"] and safety["force_over_limit_s"] == 0.0
    # Measured: 0.19 rad from the nearest joint limit, at most 0.69 of a joint speed limit, 17 N at most.
    assert safety["joint_margin_rad"] > 0.05 and safety["joint_speed_ratio"] < 0.9 and safety["max_force_N"] < 40.0
    # The switcher's belief against the true phase, frame by frame (as `evaluate` scores the
    # demos' "online" decoder). Measured 0.95 of 640 frames: it is wrong only in the slide, while
    # the contact after the bounce is being believed (18 frames) and where the slide's learned
    # duration (1.75 s, the demos' mean) runs out before the reference slide the sequencer plays
    # (1.86 s; 13 frames): never slide or lift in the approach, never back in the lift.
    confusion = np.array(safety["true_phase_confusion"])
    assert confusion[0, 1:].sum() == 0 and confusion[2, :2].sum() == 0, confusion
    assert safety["hmm_frame_accuracy"] > 0.94


def true_phase_times(episode):
    """(the blade's first touch of the stack, the first time the object rests on the blade), s."""
    t, truth = episode.logs["truth_phase"]
    return t[np.argmax(truth[:, 0] >= TOUCH_FORCE)], t[np.argmax(truth[:, 1] > 0.5)]


def test_the_oracle_switches_on_the_true_phase(shipped_skill):
    episode = run_episode(load_scenario(default_scenario_path("book")), shipped_skill,
                          options=ablated_options("oracle", ControllerOptions()))
    assert episode.result.success, (episode.result, episode.events)
    touch, rests = true_phase_times(episode)
    t, decided = episode.logs["primitive_sensed"]
    decided = decided[:, 0]
    # The oracle steps every 10 ms: it decides in the cycle after the truth changed.
    assert 0.0 <= t[np.argmax(decided >= 2)] - touch <= 0.011
    # The lift: the closing lead after the cycle that saw the book on the blade (one more
    # cycle when the lead's 0.5 s, summed from 10 ms steps, rounds below it).
    lead = ControllerOptions().sequencer.close_lead_s
    assert lead <= t[np.argmax(decided >= 3)] - rests <= lead + 0.021


def test_an_untared_sensor_offset_is_measured_at_rest_and_removed(shipped_skill):
    # The same episode (the same sensor noise) with and without a 1.9 N offset on the sensor.
    scenario = load_scenario(default_scenario_path("book"))
    biased = load_scenario(default_scenario_path("book"))
    biased.sensor.force_bias = [1.2, -0.9, 1.1]
    runs = {name: run_episode(scene, shipped_skill, options=options, max_time=1.0) for name, scene, options in [
        ("clean", scenario, ControllerOptions()), ("biased", biased, ControllerOptions()),
        ("untared", biased, ablated_options("no-start-tare", ControllerOptions()))]}
    t, clean = runs["clean"].logs["wrench_T"]
    after_tare = t >= 0.05 + ControllerOptions().start_tare_s
    for name, bound in (("biased", 0.02), ("untared", None)):
        t_other, wrench_T = runs[name].logs["wrench_T"]
        assert np.array_equal(t, t_other)
        error = np.abs(wrench_T[after_tare, :3] - clean[after_tare, :3]).max()
        if bound is None:   # without the tare the offset stays, shifted to T (|f| the same)
            assert error > 1.0
        else:               # the estimate's error: the filtered noise averaged over the window
            assert error < bound, error


def test_the_oracle_needs_the_sim_stations_truth(shipped_skill):
    builder = DiagramBuilder()
    station = builder.AddNamedSystem("station", build_hardware_station(HardwareConfig(lcm_url="memq://")))
    controller = builder.AddNamedSystem("controller", build_controller(
        shipped_skill, RigidTransform(), np.array(Q_SCOOP_READY),
        ablated_options("oracle", ControllerOptions(derive_press_gain=False))))
    with pytest.raises(ConfigError, match="the oracle switcher needs the sim station's truth.phase"):
        connect(builder, station, controller)


def test_the_hand_rules_can_be_put_back_and_taken_out_by_name():
    options = ControllerOptions()
    assert options.sequencer.contact_force_fraction == 0.25 and not options.sequencer.slide_timer
    assert ablated_options("no-force-guard", options).sequencer.contact_force_fraction is None
    assert ablated_options("slide-timer", options).sequencer.slide_timer
    assert ablated_options("no-low-pass", options).trajectory_cutoff_hz is None
    assert not ablated_options("no-monotone", options).monotone_slide
    no_press = ablated_options("no-press", options)
    assert no_press.sequencer.press_gain == 0.0 and not no_press.derive_press_gain
    assert ablated_options("no-retry-hop", options).sequencer.retry_hop == 0.0
    assert ablated_options("same-aim-retry", options).sequencer.retry_edge_margin is None
    assert options.sequencer.retry_edge_margin == 0.005
    assert ablated_options("no-guard-descent", options).sequencer.guard_depth == 0.0
    assert options.sequencer.guard_speed == 0.05 and ablated_options("slow-guard-descent", options).sequencer.guard_speed == 0.02
    assert ablated_options("oracle", options).oracle_switcher
    assert ablated_options("no-start-tare", options).start_tare_s == 0.0 < options.start_tare_s
    unsearched = ablated_options("no-contact-search", options)
    assert options.supervisor.blocked_force_N == 15.0 and unsearched.supervisor.blocked_force_N is None
    assert (options.sequencer.blocked_raise, options.sequencer.guard_depth) == (0.03, 0.06)
    assert (unsearched.sequencer.blocked_raise, unsearched.sequencer.guard_depth) == (0.0, 0.04)
    assert unsearched.supervisor.force_limit_N == options.supervisor.force_limit_N   # the rest kept
    assert options.supervisor.slide_check_s == 0.2 and ablated_options("no-slide-check", options).supervisor.slide_check_s is None
    assert ablated_options("slide-check", options) == options
    assert ablated_options("full", options) == options
    with pytest.raises(ConfigError, match="--ablation: expected one of full, "):
        ablated_options("no-learning", options)


def test_the_slide_check_runs_on_the_skills_failure_model_and_is_off_without_one(shipped_skill):
    from drake_lfd.app.controller import supervisor_rules

    assert shipped_skill.lift_load_model is not None
    rules = supervisor_rules(shipped_skill, ControllerOptions())
    assert rules.slide_check_s == 0.2 and len(rules.slide_force_model) == len(shipped_skill.lift_load_model)
    untrained = supervisor_rules(dc.replace(shipped_skill, lift_load_model=None), ControllerOptions())
    assert untrained.slide_check_s is None and untrained.lift_load_model is None   # the hand threshold's lift check
    assert supervisor_rules(shipped_skill, ablated_options("no-slide-check", ControllerOptions())).slide_check_s is None


@pytest.mark.slow
@pytest.mark.parametrize("object_name", OBJECTS)
def test_the_learned_skill_picks_each_object(shipped_skill, object_name):
    episode = run_episode(load_scenario(default_scenario_path(object_name)), shipped_skill)
    assert episode.result.success, (episode.result, episode.events)


@pytest.mark.slow
@pytest.mark.parametrize("object_name", ["book", "notebook"])
def test_a_missed_first_slide_is_recovered_by_the_retry(shipped_skill, object_name):
    miss = OBJECT_SPECS[object_name].width / 2 + 0.07 + 0.03
    options = ControllerOptions(first_attempt_offset_W=(0.0, miss, 0.0))
    episode = run_episode(load_scenario(default_scenario_path(object_name)), shipped_skill, options=options)
    assert episode.result.success, (episode.result, episode.events)
    assert episode.retries >= 1
    assert any(decision == "RETRY" for _, decision, _ in episode.events)


@pytest.mark.slow
def test_the_contact_search_finds_a_stack_higher_than_believed(shipped_skill):
    # The stack 3.8 cm above where the controller believes it: the blade meets its side. The
    # shipped controller's contact search retries 3 cm higher once (a blocked approach) and picks
    # the book. Without it, contact is never decided: the approach runs out (5 s), the retry aims
    # 5 mm further in (the step onto the stack after a run-out) against the stack's side, and the
    # arm stops, safely, without the book.
    from drake_lfd.station.sim.station import X_WK_of

    scenario = load_scenario(default_scenario_path("book"))
    believed = X_WK_of(scenario)
    scenario.stack_position = [*scenario.stack_position[:2], scenario.stack_position[2] + 0.038]
    runs = {name: run_episode(scenario, shipped_skill, X_WK_believed=believed,
                              options=ablated_options(name, ControllerOptions()), max_time=max_time)
            for name, max_time in (("full", 12.0), ("no-contact-search", 16.5))}
    searched = runs["full"]
    assert searched.result.success, (searched.result, searched.events)
    assert searched.retries == 1 and "approach blocked" in searched.events[0][2]
    assert run_summary(searched)["stopped_safely"]
    stalled = runs["no-contact-search"]
    assert not stalled.result.success and stalled.stopped, stalled.events
    assert stalled.events[0][1] == "RETRY" and "approach ran out" in stalled.events[0][2]
    assert not any("approach blocked" in reason for _, _, reason in stalled.events)
    assert run_summary(stalled)["stopped_safely"]


@pytest.mark.slow
def test_a_retry_after_an_empty_slide_aims_nearer_the_stack_edge(shipped_skill_file):
    # The standard spec's seed-1 episode 22: a clamp turned so that its nearest corner lies 6.8 mm
    # behind the stack's edge, nearer than the demos' touchdown (9.1 mm). The first slide lifts
    # nothing; without the push back, aimed again at the demos' contact, every retry lifts nothing
    # too; aimed 5 mm behind the believed edge, the second attempt picks the clamp (and so does the
    # shipped controller, which also pushes the clamp back first).
    from drake_lfd.app.campaign import draw_episodes, run_spec
    from drake_lfd.app.campaign_spec import CampaignSpec

    spec = CampaignSpec(skill=str(shipped_skill_file), episodes=23, seed=1)
    episode = draw_episodes(spec)[22]
    assert episode.object == "clamp"
    names = ("full", "no-push-back", "no-push-back+same-aim-retry")
    runs = {name: run_spec(dc.replace(spec, ablation=name), episode) for name in names}
    for name in names[:2]:
        assert runs[name]["success"] and runs[name]["attempts"] == 2, runs[name]["events"]
        assert "slide failed" in runs[name]["events"][0][2] and runs[name]["stopped_safely"]
    assert not runs[names[2]]["success"] and runs[names[2]]["attempts"] == 3


@pytest.mark.slow
def test_a_push_back_retry_picks_a_book_over_the_stacks_edge(shipped_skill_file):
    # The moved-stack spec's episode 70: a book turned 7 degrees, a corner 7 mm over the stack's
    # edge, the stack 1.5 cm lower than believed. Without the push back every attempt comes down on
    # the book's top and lifts nothing; with it the first retry pushes the book back and the second
    # attempt picks it, safely.
    from drake_lfd.app.campaign import draw_episodes, run_spec
    from drake_lfd.app.campaign_spec import load_campaign_spec

    spec = dc.replace(load_campaign_spec(Path(__file__).parents[2] / "examples" / "campaigns" / "moved_stack.yaml"),
                      skill=str(shipped_skill_file), episodes=71)
    episode = draw_episodes(spec)[70]
    assert episode.object == "book"
    runs = {name: run_spec(dc.replace(spec, ablation=name), episode) for name in ("no-push-back", "full")}
    assert not runs["no-push-back"]["success"] and runs["no-push-back"]["true_touch_s"] is None
    pushed = runs["full"]
    assert pushed["success"] and pushed["attempts"] == 2 and pushed["stopped_safely"], pushed["events"]
    assert pushed["true_touch_s"] is not None   # the second attempt met the stack, in front of the book



@pytest.mark.slow
def test_the_slide_check_retries_a_book_shoved_along_the_stack_before_it_is_out_of_reach(shipped_skill_file):
    # The standard spec's episode 5 at seed 2: the blade comes down on the book's top (the book 12 mm
    # behind the edge, the stack 6 mm lower than believed) and the first slide shoves the book 16 cm
    # along the stack, pressing on nothing; judged at the lift, every retry then slides on the empty
    # stack (the ablation no-slide-check: the book is lost). With the slide check the slide retries
    # 0.2 s in, and the second attempt picks the book.
    from drake_lfd.app.campaign import draw_episodes, run_spec
    from drake_lfd.app.campaign_spec import load_campaign_spec

    spec = dc.replace(load_campaign_spec(Path(__file__).parents[2] / "examples" / "campaigns" / "standard.yaml"),
                      skill=str(shipped_skill_file), episodes=6, seed=2)
    episode = draw_episodes(spec)[5]
    assert episode.object == "book"
    checked = run_spec(spec, episode)   # the check ships (the variant slide-check became the default)
    assert checked["success"] and checked["attempts"] == 2 and checked["stopped_safely"], checked["events"]
    retry = next(event for event in checked["events"] if event[1] == "RETRY")
    assert retry[2].startswith("slide empty") and retry[0] < checked["executed_slide_s"] + 0.25
    assert checked["true_object_touch_s"] < checked["executed_slide_s"] < checked["true_touch_s"]


@pytest.mark.slow
def test_a_jammed_blade_is_stopped_within_one_control_period(shipped_skill_file):
    # The standard spec's episode 24 with the first attempt aimed 5 mm behind the believed edge
    # (the variant edge-aim) and its slide judged at the lift (no-slide-check: with the check the
    # retry's slide, pressing -4.9 N, is itself retried 0.2 s in, before the jam): the retry's fast
    # approach jams the blade on the stack's edge at 0.91 of the joint speed limit. The supervisor's 10 ms STOP and the retreat through the pose source
    # kept the force over the 40 N limit for 18 ms (peak 45.7 N); the force stop at the command
    # rate ends it within the 10 ms control period, without a spike from the stop itself. (The
    # controller before 94c012c: since, the retry after that run-out aims 5 mm further onto the
    # stack and picks the block; keep-aim-after-run-out keeps the jam.)
    from drake_lfd.app.campaign import draw_episodes, run_spec
    from drake_lfd.app.campaign_spec import load_campaign_spec

    spec = dc.replace(load_campaign_spec(Path(__file__).parents[2] / "examples" / "campaigns" / "standard.yaml"),
                      skill=str(shipped_skill_file), episodes=25,
                      ablation="edge-aim+no-slide-check+keep-aim-after-run-out")
    episode = draw_episodes(spec)[24]
    assert episode.object == "wooden_block"
    record = run_spec(spec, episode)
    assert record["events"][-1][1] == "STOP" and "force stop" in record["events"][-1][2], record["events"]
    assert 0.005 <= record["force_over_limit_s"] <= 0.010 and record["stopped_safely"]
    assert record["max_force_N"] < 45.0


def test_the_supervisor_s_approach_time_limit_waits_for_the_slower_retry_descent(shipped_skill):
    """The guard descent at 5 cm/s in the first attempt and at 2 cm/s in a retry: the pose source
    runs both; the supervisor's approach time limit (the learned approach, its descent to full
    depth, the dwell) waits for the slower."""
    from drake_lfd.station.sim.station import X_WK_of

    X_WTc = nominal_contact_pose(shipped_skill, X_WK_of(load_scenario(default_scenario_path("book"))))
    options = ControllerOptions(servo=SimDriver.servo)
    for ablation, first in (("full", 0.05), ("slow-guard-descent", 0.02)):
        controller = build_controller(shipped_skill, X_WTc, np.array(Q_SCOOP_READY), ablated_options(ablation, options))
        rules = controller.GetSubsystemByName("pose_source").rules
        assert (rules.guard_speed, rules.retry_guard_speed) == (first, 0.02)
        limit = controller.GetSubsystemByName("supervisor").rules.approach_timeout_s
        assert limit == pytest.approx(shipped_skill.primitive_durations[0] + options.sequencer.guard_depth / 0.02
                                      + options.approach_dwell_s)


@pytest.mark.parametrize("joint, side", [(1, "lower"), (2, "upper"), (5, "lower")])
def test_an_arm_at_rest_within_the_margin_of_a_joint_limit_is_commanded_back_inside_and_moves(shipped_skill, joint,
                                                                                                side):
    """The diff IK starts from the measured positions brought inside its limits. Before, the
    controller wired the measured state into the integrator's robot_state port, and Drake's
    initialization event then put the unclipped positions back: its QP had no solution from there
    (at 9 of the 14 limits, 3 mrad inside, from the ready pose), and it held the arm that step,
    at some limits (joint 2's lower) every step."""
    from pydrake.systems.analysis import Simulator
    from drake_lfd.app.controller import initialize_controller
    from drake_lfd.robot import panda_params
    from drake_lfd.station.sim.station import X_WK_of
    from drake_lfd.systems.diff_ik import commanded_joint_limits, status_changes

    q0 = np.array(Q_SCOOP_READY)
    q0[joint] = panda_params.Q_MIN[joint] + 0.003 if side == "lower" else panda_params.Q_MAX[joint] - 0.003
    X_WTc = nominal_contact_pose(shipped_skill, X_WK_of(load_scenario(default_scenario_path("book"))))
    controller = build_controller(shipped_skill, X_WTc, q0, ControllerOptions(servo=SimDriver.servo))
    simulator = Simulator(controller)
    context = simulator.get_mutable_context()
    controller.GetInputPort("panda.state_estimated").FixValue(context, np.concatenate([q0, np.zeros(7)]))
    controller.GetInputPort("ft_sensor.wrench").FixValue(context, np.zeros(6))
    initialize_controller(controller, context, q0)
    diff_ik = controller.GetSubsystemByName("diff_ik")
    with status_changes() as changes:
        simulator.AdvanceTo(0.3)
    assert changes == []  # a solution at every step
    q = diff_ik.GetOutputPort("joint_positions").Eval(diff_ik.GetMyContextFromRoot(context))
    q_min, q_max = commanded_joint_limits()
    assert np.all(q >= q_min - 1e-6) and np.all(q <= q_max + 1e-6)  # inside, to the QP's tolerance
    assert np.linalg.norm(np.delete(q - q0, joint)) > 1e-2  # and it follows the skill's motion


@pytest.mark.slow
def test_a_diff_ik_step_without_a_solution_brakes_the_arm_and_the_pick_goes_on():
    """Plate 13 of teacher session 7's injected misses, on the controller of the time (the ablation
    keep-aim-after-run-out) with OSQP's default cap of 4000 iterations: its second retry's blend has
    a QP step without a solution at 16.31 s, at 0.73 of joint 6's speed limit. Held (Drake's
    integrator), that step braked the arm at ~190 rad/s^2: a 52 N inertial force stop and 1.14 x the
    joint's speed limit (benchmarks/results/held_step_brake/plate_13.md). Braked within the
    acceleration limits, the arm goes on and the pick succeeds."""
    from unittest import mock

    import drake_lfd.systems.diff_ik as diff_ik
    from drake_lfd.app.campaign import draw_episodes, run_spec
    from drake_lfd.app.campaign_spec import spec_of_results

    results = Path(__file__).parents[2] / "benchmarks" / "results" / "teacher_seed7"
    spec = spec_of_results(json.loads((results / "inject_miss_seed11_60" / "results.json").read_text()),
                           skill=str(results / "recipe" / "skill.npz"), ablation="keep-aim-after-run-out")
    with mock.patch.object(diff_ik, "OSQP_MAX_ITERATIONS", 4000):
        record = run_spec(spec, draw_episodes(spec)[13])
    assert [status for _, status in record["diff_ik_failures"]] == ["no solution"]
    assert record["diff_ik_failures"][0][0] == pytest.approx(16.31)
    assert record["success"] and record["stopped_safely"] and record["force_over_limit_s"] == 0.0
    assert record["joint_speed_ratio"] < 1.0 and record["max_force_N"] < 40.0


@pytest.mark.slow
def test_a_stuck_diff_ik_is_stopped_before_it_sprints(shipped_skill_file):
    # The wider draws' episode 37 (examples/campaigns/wider.yaml): the retry's slide pins a joint at
    # its limit, the diff IK stops while the skill's pose runs on, and 0.45 s later it found a way
    # and closed the 2.5 cm gap at the joint speed limit: the blade hit the stack at 0.4 m/s, 56 N,
    # the measured joint speed 1.002x the Panda's limit. The tracking rule stops it first, the
    # joints held.
    from drake_lfd.app.campaign import draw_episodes, run_spec
    from drake_lfd.app.campaign_spec import load_campaign_spec

    spec = dc.replace(load_campaign_spec(Path(__file__).parents[2] / "examples" / "campaigns" / "wider.yaml"),
                      skill=str(shipped_skill_file))
    episode = draw_episodes(spec)[37]
    assert episode.object == "clamp"
    record = run_spec(spec, episode)
    assert record["events"][-1][1] == "STOP" and record["events"][-1][2].startswith("tracking lost"), record["events"]
    assert record["stopped_safely"] and record["joint_speed_ratio"] < 0.95
    assert 0.01 < record["max_tracking_lag_m"] < 0.015


@pytest.mark.slow
def test_the_lift_at_decision_variant_lifts_when_the_switcher_decides(shipped_skill):
    # The variant executes the decided lift at once (no slide's rest first): at every logged
    # sample the executed primitive is the decided one or trails it by the one 10 ms cycle the
    # log's sampling puts between them, and the book is picked as by the shipped controller.
    options = ablated_options("lift-at-decision", ControllerOptions())
    episode = run_episode(load_scenario(default_scenario_path("book")), shipped_skill, options=options)
    assert episode.result.success and episode.retries == 0, (episode.result, episode.events)
    (t, executed), (_, decided) = episode.logs["primitive"], episode.logs["primitive_sensed"]
    executed, decided = executed[:, 0], decided[:, 0]
    lagging = np.flatnonzero(executed != decided)
    assert np.all(executed[lagging] == decided[lagging - 1]) and list(np.unique(executed)) == [1, 2, 3]
    assert t[np.argmax(executed >= 3)] - t[np.argmax(decided >= 3)] <= 0.01 + 1e-9
    # The lift starts from where the slide is: the command does not jump (the joints' steps stay
    # those of the arm's speed limits, as everywhere else in the run).
    summary = run_summary(episode)
    assert summary["joint_speed_ratio"] < 0.9 and summary["stopped_safely"]


def test_the_command_is_shaped_when_the_driver_rate_limits_it(shipped_skill):
    """run_loop asks the driver: behind a real Panda's driver (the scenario's command interface
    with libfranka's limiter, or the hardware config's) the controller shapes its command; on
    the plain sim station it does not, and an explicit option wins."""
    from drake_lfd.station.scenario import ROBOT_DRIVER

    plain = load_scenario(default_scenario_path("book"))
    behind_driver = dc.replace(plain, command_interface=ROBOT_DRIVER)
    for scenario, options, shaped in ((plain, ControllerOptions(), False), (behind_driver, ControllerOptions(), True),
                                      (behind_driver, ablated_options("no-command-shaping", ControllerOptions()), False)):
        _, controller, _, _ = build_episode_diagram(scenario, shipped_skill, options=options)
        assert controller.HasSubsystemNamed("command_shaper") == shaped
        if shaped:   # the shaper brakes once the force stop latches; the supervisor reads its lag (rule 2c)
            feeds = {(sink.get_name(), sink.get_input_port(i).get_name()): (source.get_name(),
                                                                             source.get_output_port(o).get_name())
                     for (sink, i), (source, o) in controller.connection_map().items()}
            assert feeds[("command_shaper", "brake")] == ("force_stop", "tripped")
            assert feeds[("supervisor", "command_lag")] == ("command_shaper", "lag")
    assert HardwareConfig().driver_interface().limit_rate   # a real driver rate-limits


@pytest.mark.slow
def test_behind_a_real_panda_driver_the_shaped_command_picks_safely(shipped_skill_file):
    """The robot-driver campaign's episode 5 (seed 0): through the driver's 30 Hz low-pass and
    libfranka's rate limiter, the shaped command picks the book at the first attempt, safely
    (the unshaped one rang in the limiter: its first slide pressed on nothing and its retry hit
    the force limit, `benchmarks/results/robot_driver/`)."""
    from drake_lfd.app.campaign import draw_episodes, run_spec
    from drake_lfd.app.campaign_spec import CampaignSpec
    from drake_lfd.station.scenario import ROBOT_DRIVER

    spec = CampaignSpec(skill=str(shipped_skill_file), episodes=6, seed=0, command_interface=ROBOT_DRIVER)
    record = run_spec(spec, draw_episodes(spec)[5])
    assert record["success"] and record["attempts"] == 1, record["events"]
    assert record["stopped_safely"] and record["joint_speed_ratio"] < 1.0 and record["force_over_limit_s"] == 0.0
