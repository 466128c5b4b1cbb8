"""Campaign bookkeeping: the draws stay in their ranges, Wilson intervals, the report."""

import numpy as np
import pytest

from drake_lfd.app.campaign import draw_episodes, scenario_of, summarize, wilson_interval
from drake_lfd.app.campaign_spec import CampaignSpec, Perturbations
from drake_lfd.analysis.campaign_report import write_campaign_report
from drake_lfd.analysis.campaign_report import COLUMNS
from drake_lfd.station.scenario import OBJECTS


@pytest.mark.parametrize("k, n, expected", [
    (0, 10, (0.0, 0.2775)),       # closed form: z^2 / (n + z^2) for k = 0
    (5, 10, (0.2366, 0.7634)),
    (97, 100, (0.9155, 0.9897)),
    (10, 10, (0.7225, 1.0)),
])
def test_wilson_interval(k, n, expected):
    np.testing.assert_allclose(wilson_interval(k, n), expected, atol=1e-4)


def test_draws_are_balanced_reproducible_and_in_range():
    p, spec = Perturbations(), CampaignSpec(episodes=25, seed=4)
    specs = draw_episodes(spec)
    assert [s.object for s in specs] == list(OBJECTS) * 5
    assert specs == draw_episodes(spec)
    for s in specs:
        assert abs(s.stack_position[0] - 0.5) <= p.stack_xy and abs(s.stack_position[1]) <= p.stack_xy
        assert abs(s.stack_position[2] - 0.40) <= p.stack_height
        assert abs(s.believed_stack_position[0] - s.stack_position[0]) <= p.believed_stack_xy
        assert s.believed_stack_position[2] == 0.40          # the height is found by contact
        assert abs(s.object_yaw_deg) <= p.object_yaw_deg and s.object_edge_gap >= p.min_edge_gap
        assert s.miss_offset_y == 0.0
        assert scenario_of(spec, s).object == s.object
    assert all(abs(s.miss_offset_y) > 0.14 for s in draw_episodes(CampaignSpec(episodes=5, seed=4, inject_miss=True)))


def test_summary_and_report(tmp_path):
    results = [{"object": "book", "success": True, "reason": "lifted on the scoop", "attempts": 1},
               {"object": "book", "success": False, "reason": "object not on the scoop", "attempts": 3},
               {"object": "plate", "success": True, "reason": "lifted on the scoop", "attempts": 2}]
    rows = summarize(results)
    assert [r["object"] for r in rows] == ["book", "plate", "all"]
    assert rows[-1]["successes"] == 2 and rows[-1]["mean_attempts"] == 2.0
    assert rows[0]["failures"] == "object not on the scoop (1)"
    paths = write_campaign_report(tmp_path, rows, COLUMNS, header={"episodes": 3})
    assert "| book | 2 | 1 |" in paths[0].read_text()
    assert paths[-1].read_bytes().startswith(b"\x89PNG")
    assert "true phase" not in paths[0].read_text()  # these episodes carry no truth


def test_the_report_holds_the_switches_against_the_true_phase(tmp_path):
    episode = {"object": "book", "success": True, "reason": "lifted on the scoop", "attempts": 1, "events": [],
               "true_touch_s": 2.0, "executed_slide_s": 2.02, "true_on_blade_s": 3.0, "executed_lift_s": 4.1,
               "contact_guard_s": 0.0, "true_phase_confusion": [[200, 0, 0], [2, 150, 8], [0, 0, 240]]}
    text = write_campaign_report(tmp_path, summarize([episode]), COLUMNS, {}, [episode])[0].read_text()
    assert "| this campaign | 1 | 20 (20 … 20) | 20 | 1 (100 %) | 0 (0 %) | - | 1.10 (1.10 … 1.10) | 0 | 0 | 0.983 (0.983) |" in text  # 590 of 600 frames
    assert "| 2 | 2 | 150 | 8 |" in text


def test_campaigns_side_by_side(tmp_path):
    import json

    from drake_lfd.analysis.campaign_report import ablation_campaigns, comparison_table

    def write(name, outcomes):
        folder = tmp_path / name
        folder.mkdir()
        episodes = [{"object": obj, "success": ok, "reason": "lifted on the scoop" if ok else "object not on the scoop",
                     "attempts": 1} for obj, ok in outcomes]
        (folder / "episodes.json").write_text(json.dumps({"header": {}, "episodes": episodes}))

    write("slide-timer", [("book", True), ("plate", False)])
    write("full", [("book", True), ("plate", True)])
    write("zz-other", [("book", False), ("plate", True)])
    campaigns = ablation_campaigns(tmp_path)
    assert [name for name, _ in campaigns] == ["full", "slide-timer", "zz-other"]
    table = comparison_table(campaigns)
    assert "| full | 1/1 (21–100 %) | 1/1 (21–100 %) | 2/2 (34–100 %) | - |" in table
    assert "| slide-timer | 1/1 (21–100 %) | 0/1 (0–79 %) | 1/2 (9–91 %) | object not on the scoop (1) |" in table


def test_failure_kinds_drop_the_measured_figure():
    from drake_lfd.analysis.campaign_report import failure_kind

    assert failure_kind("lifted only 0.3 cm") == failure_kind("lifted only -0.0 cm") == "lifted < 5 cm"
    assert failure_kind("object not on the scoop") == "object not on the scoop"
