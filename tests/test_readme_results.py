"""The README's closed-loop tables are the committed result files, regenerated, and its speed
figures are the committed benchmark runs."""

import json
from pathlib import Path

import pytest

from drake_lfd.analysis.campaign_report import ablation_campaigns, comparison_table

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def _text(path):
    """A markdown file's lines without their indentation (a table inside a list item is indented)."""
    return "\n".join(line.strip() for line in path.read_text().splitlines())


def _table_from(path, first):
    """The markdown table of `path` whose header row starts with `first`."""
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(first))
    end = next((i for i in range(start, len(lines)) if not lines[i].startswith("|")), len(lines))
    return "\n".join(lines[start:end])


def test_the_shipped_ablation_table_is_in_the_readme_and_the_earlier_ones_in_the_history():
    readme, history = _text(ROOT / "README.md"), _text(RESULTS / "HISTORY.md")
    # the shipped controller's, the controller before the empty-slide check (controller_734fd09/), before the guard
    # descent's 5 cm/s (controller_b311c4e/), the controller before the push back (controller_fa3e397/), the hand
    # press gain's (controller_4ee3eeb/), the controller before the retry's set-back
    # (controller_c239e75/), before the informed retry (previous_controller/) and the steady
    # teacher's skill's
    for folder, least, document in (("ablations", 18, readme), ("controller_734fd09/ablations", 8, history),
                                    ("controller_b311c4e/ablations", 8, history),
                                    ("controller_fa3e397/ablations", 8, history),
                                    ("controller_4ee3eeb/ablations", 8, history),
                                    ("controller_c239e75/ablations", 8, history),
                                    ("previous_controller/ablations", 8, history),
                                    ("steady_teacher/ablations", 8, history)):
        campaigns = ablation_campaigns(RESULTS / folder)
        assert campaigns[0][0] == "full" and len(campaigns) >= least, folder
        assert comparison_table(campaigns) in document, folder


@pytest.mark.parametrize("folder", ["standard_seed0_100", "standard_seed2_100", "moved_stack_seed0_100",
                                    "moved_stack_no_contact_search_seed0_100", "wider_seed5_40", "robot_driver/full"])
def test_the_readme_campaign_tables_are_their_reports(folder):
    assert _table_from(RESULTS / folder / "campaign.md", "| object |") in _text(ROOT / "README.md")


def test_the_readme_robot_driver_table_is_its_campaigns():
    """The standard campaign through a real Panda driver's command path, the shipped controller
    against its ablation no-command-shaping."""
    campaigns = ablation_campaigns(RESULTS / "robot_driver")
    assert [name for name, _ in campaigns] == ["full", "no-command-shaping"]
    assert comparison_table(campaigns) in _text(ROOT / "README.md")


def test_the_readme_fault_table_is_the_fault_campaigns():
    assert _table_from(RESULTS / "faults_seed0_50" / "faults.md", "| condition |") in _text(ROOT / "README.md")


def test_the_readme_driver_path_fault_figures_are_their_campaigns():
    """The faults row's figure through the robot driver's path: every condition's successes, and
    no episode of any left unsafe."""
    folders = sorted((RESULTS / "robot_driver_faults").glob("*/results.json"))
    episodes = [json.loads(path.read_text())["episodes"] for path in folders]
    figures = {f"{sum(e['success'] for e in each)} / {len(each)}" for each in episodes}
    unsafe = sum(not e["stopped_safely"] for each in episodes for e in each)
    assert len(folders) == 7 and len(figures) == 1
    assert f"through a real Panda driver's command path too: {figures.pop()} in each, {unsafe} unsafe" in \
        _measured_row("| faults (7 conditions × 50 episodes) |")


def _measured_row(first):
    """The README's row of the targets table ("The open issues' targets") that starts with `first`."""
    return next(line for line in _text(ROOT / "README.md").splitlines() if line.startswith(first))


def _cells(text, first):
    """The cells of the markdown row of `text` that starts with `first`."""
    line = next(line for line in text.splitlines() if line.startswith(first))
    return [cell.strip() for cell in line.strip("|").split("|")]


def test_the_readme_speed_figures_are_the_committed_benchmark_runs():
    closed_loop = (RESULTS / "benchmarks" / "closed_loop.txt").read_text()
    replay_ratio = _cells(closed_loop, "| (b)/(a'), the median of the rounds' |")[1]
    stepped = _cells(closed_loop, "| controller tick p50 / p99 / max")[1].split(" / ")[1]
    inside = _cells(closed_loop, "| the same, in one AdvanceTo")[1].split(" / ")[1]
    assert f"**{replay_ratio}**" in _measured_row("| closed loop / the same episode replayed open loop |")
    tick_row = _measured_row("| controller tick p99 ")
    assert f"**{stepped} µs** stepped from Python" in tick_row and f"**{inside} µs** inside one" in tick_row
    rows = json.loads((RESULTS / "campaign_throughput" / "campaign_throughput.json").read_text())["rows"]
    efficiency = {r["backend"]: r["episodes_per_minute"] for r in rows if r["workers"] == "2 vs 1"}
    assert f"**{efficiency['local']:.2f} / {efficiency['ray']:.2f}**" in _measured_row("| 2-worker scaling, ")


def _successes(folder):
    """'k / n' of a committed campaign folder's results.json."""
    episodes = json.loads((RESULTS / folder / "results.json").read_text())["episodes"]
    return f"{sum(bool(e['success']) for e in episodes)} / {len(episodes)}"


def _listed(figures):
    """Bold figures as the README lists them: **a**, **b** and **c**."""
    bold = [f"**{figure}**" for figure in figures]
    return bold[0] if len(bold) == 1 else ", ".join(bold[:-1]) + " and " + bold[-1]


STANDARD_SEEDS = ["standard_seed0_100", "standard_seed1_100", "standard_seed2_100", "standard_seed3_100",
                  "standard_seed4_100"]


@pytest.mark.parametrize("row, folders", [
    ("| standard campaign, 100 episodes (five seeds) |", STANDARD_SEEDS),
    ("| the 5-demo skill, 100 episodes |", ["five_demos_seed3_100", "five_demos_seed0_100"]),
    ("| injected first-slide misses recovered, by the learned failure model |", ["inject_miss_seed11_60"]),
    ("| other teacher sessions' skills (learned end to end, outliers left out;",
     ["teacher_seed7/standard_seed0_100", "teacher_seed8/standard_seed0_100", "teacher_seed7/moved_stack_seed0_100",
      "teacher_seed7/inject_miss_seed11_60", "teacher_seed9/standard_seed0_100", "teacher_seed9/inject_miss_seed11_60",
      "teacher_seed9/moved_stack_seed0_100", "teacher_seed8/moved_stack_seed0_100"]),
    ("| moved and turned stack, 100 episodes (six seeds) |",
     ["moved_stack_seed0_100", "moved_stack_seed1_100", "moved_stack_seed2_100", "moved_stack_seed3_100",
      "moved_stack_seed4_100", "moved_stack_seed5_100"]),
])
def test_the_readme_success_figures_are_the_committed_campaigns(row, folders):
    measured = _measured_row(row).strip("|").split("|")[1].strip()
    assert measured.startswith(_listed([_successes(folder) for folder in folders])), measured


def test_the_readme_switching_figures_are_the_standard_campaigns():
    """The targets table's contact timing and frame accuracies (the belief's, the decided primitive's) are
    the standard campaigns' records, seed by seed."""
    from drake_lfd.analysis.switch_timing import CONTACT_WITHIN_S, switch_timing

    timings = [switch_timing(json.loads((RESULTS / folder / "results.json").read_text())["episodes"])
               for folder in STANDARD_SEEDS]
    contact = _measured_row("| contact decided within 30 ms of the touch / before the touch |")
    for seed, timing in enumerate(timings):
        delays = timing.contact_delay_s
        within = sum(0 <= d <= CONTACT_WITHIN_S + 1e-9 for d in delays)
        before = sum(delays < 0)
        assert f"**{100 * within / len(delays):.0f} %** / **{100 * before / len(delays):.0f} %** at seed {seed}" \
            in contact
    belief = [f"{t.confusion.trace() / t.confusion.sum():.3f}" for t in timings]
    assert _listed(belief) in _measured_row("| the belief's frame accuracy vs the true phase |")
    decided = [f"{t.decision_confusion.trace() / t.decision_confusion.sum():.3f}" for t in timings]
    assert _listed(decided) in _measured_row("| the decided primitive's frame accuracy vs the true phase")


def test_the_readme_switching_figures_of_the_other_teacher_sessions_are_their_campaigns():
    from drake_lfd.analysis.switch_timing import CONTACT_WITHIN_S, switch_timing

    for folder in ("teacher_seed7/standard_seed0_100", "teacher_seed8/standard_seed0_100", "teacher_seed9/standard_seed0_100"):
        timing = switch_timing(json.loads((RESULTS / folder / "results.json").read_text())["episodes"])
        delays = timing.contact_delay_s
        within, before = sum(0 <= d <= CONTACT_WITHIN_S + 1e-9 for d in delays), sum(delays < 0)
        assert (f"`{folder}/`: **{100 * within / len(delays):.0f} %** / **{100 * before / len(delays):.0f} %**"
                in _measured_row("| contact decided within 30 ms of the touch")), folder
        belief = timing.confusion.trace() / timing.confusion.sum()
        assert f"**{belief:.3f}** (`{folder}/`)" in _measured_row("| the belief's frame accuracy vs the true phase |"), folder
