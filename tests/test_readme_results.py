"""The README's closed-loop tables are the committed result files, regenerated."""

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
    # the shipped controller's, the hand press gain's (controller_4ee3eeb/), the controller before
    # the retry's set-back (controller_c239e75/), before the informed retry (previous_controller/)
    # and the steady teacher's skill's
    for folder, least, document in (("ablations", 8, readme), ("controller_4ee3eeb/ablations", 8, history),
                                    ("controller_c239e75/ablations", 8, history),
                                    ("previous_controller/ablations", 8, history),
                                    ("steady_teacher/ablations", 8, history)):
        campaigns = ablation_campaigns(RESULTS / folder)
        assert campaigns[0][0] == "full" and len(campaigns) >= least, folder
        assert comparison_table(campaigns) in document, folder


@pytest.mark.parametrize("folder", ["standard_seed0_100", "moved_stack_seed0_100",
                                    "moved_stack_no_contact_search_seed0_100"])
def test_the_readme_campaign_tables_are_their_reports(folder):
    assert _table_from(RESULTS / folder / "campaign.md", "| object |") in _text(ROOT / "README.md")


def test_the_readme_fault_table_is_the_fault_campaigns():
    assert _table_from(RESULTS / "faults_seed0_50" / "faults.md", "| condition |") in _text(ROOT / "README.md")
