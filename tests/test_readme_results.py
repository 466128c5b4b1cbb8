"""The README's closed-loop tables are the committed result files, regenerated."""

from pathlib import Path

from drake_lfd.analysis.campaign_report import ablation_campaigns, comparison_table

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def test_the_readme_ablation_tables_are_the_committed_campaigns():
    readme = (ROOT / "README.md").read_text()
    # the shipped controller's, the controller before the retry's set-back (controller_c239e75/),
    # before the informed retry (previous_controller/) and the steady teacher's skill's
    for folder, least in (("ablations", 2), ("controller_c239e75/ablations", 8), ("previous_controller/ablations", 8),
                          ("steady_teacher/ablations", 8)):
        campaigns = ablation_campaigns(RESULTS / folder)
        assert campaigns[0][0] == "full" and len(campaigns) >= least, folder
        assert comparison_table(campaigns) in readme, folder
