"""The README's closed-loop tables are the committed result files, regenerated."""

from pathlib import Path

from drake_lfd.analysis.campaign_report import ablation_campaigns, comparison_table

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def test_the_readme_ablation_tables_are_the_committed_campaigns():
    readme = (ROOT / "README.md").read_text()
    steady = ablation_campaigns(RESULTS / "steady_teacher" / "ablations")
    assert [name for name, _ in steady][:2] == ["full", "no-force-guard"] and len(steady) >= 8
    assert comparison_table(steady) in readme
    shipped = ablation_campaigns(RESULTS / "ablations")
    assert [name for name, _ in shipped][:2] == ["full", "no-force-guard"] and len(shipped) >= 3
    assert comparison_table(shipped) in readme
