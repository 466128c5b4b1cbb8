"""The campaign spec: the defaults are the standard campaign (the first version's draws, number
for number), every range and fault reaches the episode's scenario, flags override the file, and
bad input is one ConfigError naming the file and field."""

import dataclasses as dc
import json
from pathlib import Path

import numpy as np
import pytest

from drake_lfd.app.campaign import draw_episodes, scenario_of
from drake_lfd.app.campaign_spec import (CampaignSpec, Perturbations, SensorFaults, load_campaign_spec, spec_of_results,
                                         with_overrides)
from drake_lfd.cli import main
from drake_lfd.errors import ConfigError
from drake_lfd.station.scenario import default_scenario_path, load_scenario, parse_objects

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples" / "campaigns"
# draw_episodes of commit 1b440f2 (before the spec), for three campaigns.
PINNED = json.loads((ROOT / "tests" / "data" / "campaign" / "draws_1b440f2.json").read_text())
NEUTRAL = dict(stack_yaw_deg=0.0, believed_stack_yaw_deg=0.0, object_mass_scale=1.0, friction_scale=1.0,
               stack_stiffness_scale=1.0, force_bias=(0.0, 0.0, 0.0), dropouts=())


@pytest.mark.parametrize("case", PINNED["cases"], ids=lambda c: f"seed{c['seed']}-{c['objects']}")
def test_the_default_spec_repeats_the_first_versions_draws(case):
    spec = CampaignSpec(episodes=case["n"], objects=list(parse_objects(case["objects"])), seed=case["seed"],
                        inject_miss=case["inject_miss"])
    for episode, pinned in zip(draw_episodes(spec), case["episodes"], strict=True):
        drawn = dc.asdict(episode)
        assert {key: drawn[key] for key in pinned} == {key: (tuple(v) if isinstance(v, list) else v)
                                                      for key, v in pinned.items()}
        assert {key: drawn[key] for key in NEUTRAL} == NEUTRAL
        # ... and the scenario is the object's default one, moved as before.
        scenario, base = scenario_of(spec, episode), load_scenario(default_scenario_path(episode.object))
        assert scenario.sensor == dc.replace(base.sensor, seed=episode.sensor_seed)
        assert (scenario.object_mass_scale, scenario.friction_scale, scenario.stack_stiffness_scale) == (1, 1, 1)


def test_the_standard_example_is_the_default_spec():
    assert load_campaign_spec(EXAMPLES / "standard.yaml") == CampaignSpec(skill="report/skill.npz", episodes=100)


def test_the_moved_stack_example_draws_within_its_ranges():
    spec = dc.replace(load_campaign_spec(EXAMPLES / "moved_stack.yaml"), episodes=200)
    p = spec.perturbations
    assert (p.stack_xy, p.stack_height, p.stack_yaw_deg, p.object_xy, p.object_yaw_deg) == (0.05, 0.04, 5.0, 0.015, 20.0)
    episodes = draw_episodes(spec)
    stack = np.array([e.stack_position for e in episodes])
    assert np.all(np.abs(stack - [0.5, 0.0, 0.40]) <= [0.05, 0.05, 0.04])
    yaw = np.array([e.stack_yaw_deg for e in episodes])
    assert np.all(np.abs(yaw) <= 5.0) and np.ptp(yaw) > 8.0  # spread over the range
    assert np.all(np.abs([e.believed_stack_yaw_deg - e.stack_yaw_deg for e in episodes]) <= 1.0)
    assert np.all(np.abs([e.object_yaw_deg for e in episodes]) <= 20.0)
    assert scenario_of(spec, episodes[3]).stack_yaw_deg == episodes[3].stack_yaw_deg


def test_every_fault_example_loads_and_reaches_the_scenario():
    faults = {path.stem: load_campaign_spec(path) for path in sorted((EXAMPLES / "faults").glob("*.yaml"))}
    assert set(faults) == {"noise_x4", "bias_2n", "dropouts", "delay_5ms", "mass_50", "friction_30", "stiffness"}
    base = load_scenario(default_scenario_path("book"))
    scenes = {name: [scenario_of(spec, e) for e in draw_episodes(dc.replace(spec, episodes=40))]
              for name, spec in faults.items()}
    assert scenes["noise_x4"][0].sensor.force_noise_std == pytest.approx(4 * base.sensor.force_noise_std)
    assert scenes["noise_x4"][0].sensor.torque_noise_std == pytest.approx(4 * base.sensor.torque_noise_std)
    bias = np.array([s.sensor.force_bias for s in scenes["bias_2n"]])
    assert np.all(np.linalg.norm(bias, axis=1) <= 2.0) and np.max(np.linalg.norm(bias, axis=1)) > 1.5
    windows = [w for s in scenes["dropouts"] for w in s.sensor.dropouts]
    assert len(windows) > 40 and all(0.02 <= duration <= 0.05 for _, duration in windows)
    assert scenes["delay_5ms"][0].sensor.delay == 0.005
    for name, field, lo, hi in (("mass_50", "object_mass_scale", 0.5, 1.5), ("friction_30", "friction_scale", 0.7, 1.3),
                                ("stiffness", "stack_stiffness_scale", 0.3, 3.0)):
        values = np.array([getattr(s, field) for s in scenes[name]])
        assert np.all((lo <= values) & (values <= hi)) and np.ptp(values) > 0.5 * (hi - lo), name
    # A fault changes only what it names: the scenes are the standard campaign's.
    standard = draw_episodes(CampaignSpec(episodes=40))
    assert [e.stack_position for e in draw_episodes(dc.replace(faults["mass_50"], episodes=40))] == \
        [e.stack_position for e in standard]


def test_new_draws_depend_on_seed_and_index_only():
    wide = CampaignSpec(episodes=10, seed=5, perturbations=Perturbations(stack_yaw_deg=5.0, object_mass_scale=[0.5, 1.5]),
                        sensor_faults=SensorFaults(force_bias_max=2.0, dropout_rate=1.0))
    ten, three = draw_episodes(wide), draw_episodes(dc.replace(wide, episodes=3, objects=["plate"]))
    for a, b in zip(ten, three):
        assert (a.stack_yaw_deg, a.object_mass_scale, a.force_bias, a.dropouts) == \
            (b.stack_yaw_deg, b.object_mass_scale, b.force_bias, b.dropouts)
    assert ten[0].stack_yaw_deg != draw_episodes(dc.replace(wide, seed=6))[0].stack_yaw_deg


def _write(tmp_path, text):
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, message", [
    ("episodes: 0\n", "spec.yaml: episodes: expected a positive number, got 0"),
    ("objects: [book, spoon]\n", r"spec.yaml: objects: expected names of book, .*got \['book', 'spoon'\]"),
    ("ablation: no-brakes\n", "spec.yaml: ablation: expected one of full, .*got 'no-brakes'"),
    ("ablation: no-push-back+no-brakes\n", "spec.yaml: ablation: expected one of full, .*joined by '\\+'.*"),
    ("perturbations:\n  friction_scale: [1.2, 0.8]\n", r"spec.yaml: perturbations.friction_scale: expected \[lo, hi\]"),
    ("perturbations:\n  stack_stiffness_scale: [0.0, 3.0]\n", "spec.yaml: perturbations.stack_stiffness_scale must be > 0"),
    ("sensor_faults:\n  noise_scale: -1\n", "spec.yaml: sensor_faults.noise_scale must be >= 0"),
    ("sensor_faults:\n  noise: 4\n", "spec.yaml: .*noise"),                   # unknown field
    ("episodes: many\n", "spec.yaml: invalid literal for int.*'many'"),        # mistyped
    ("seed: -3\n", "spec.yaml: seed: expected a number >= 0"),
])
def test_bad_spec_fields_are_one_named_error(tmp_path, text, message):
    with pytest.raises(ConfigError, match=message):
        load_campaign_spec(_write(tmp_path, text))


def test_a_missing_spec_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match="nothere.yaml: no such campaign spec file"):
        load_campaign_spec(tmp_path / "nothere.yaml")


def test_flags_override_the_file_and_unset_flags_keep_it(tmp_path):
    spec = load_campaign_spec(_write(tmp_path, "skill: a.npz\nepisodes: 7\nseed: 3\nsensor_faults:\n  delay: 0.005\n"))
    assert with_overrides(spec, episodes=None, seed=None) == spec
    changed = with_overrides(spec, episodes=2, seed=9, skill="b.npz", inject_miss=True)
    assert (changed.episodes, changed.seed, changed.skill, changed.inject_miss) == (2, 9, "b.npz", True)
    assert changed.sensor_faults.delay == 0.005  # a field no flag sets stays the file's
    with pytest.raises(ConfigError, match="command line: episodes: expected a positive number"):
        with_overrides(spec, episodes=0)


def test_the_command_reports_bad_input_in_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    spec = _write(tmp_path, "episodes: 2\nablation: nope\n")
    assert main(["campaign", "--config", str(spec), "--skill", "x.npz", "-o", str(out)]) == 2
    assert "spec.yaml: ablation: expected one of" in capsys.readouterr().err
    assert main(["campaign", "--config", str(_write(tmp_path, "episodes: 2\n")), "-o", str(out)]) == 2
    assert "skill: no skill file (give --skill or the spec's skill)" in capsys.readouterr().err
    assert main(["campaign", "--skill", "x.npz", "--objects", "book,spoon", "-o", str(out)]) == 2
    assert "--objects 'book,spoon'" in capsys.readouterr().err
    assert not out.exists()


def test_a_campaigns_results_give_back_its_spec():
    # benchmarks re-run a campaign's episodes from its results.json: the spec there (JSON: tuples
    # became lists) loads back to the spec that ran, and so to the same draws.
    spec = with_overrides(load_campaign_spec(EXAMPLES / "moved_stack.yaml"), episodes=6, seed=4,
                          ablation="no-contact-search")
    results = {"spec": json.loads(json.dumps(dc.asdict(spec)))}
    assert spec_of_results(results) == spec
    assert draw_episodes(spec_of_results(results)) == draw_episodes(spec)
