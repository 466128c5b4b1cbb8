"""The README's closed-loop tables are the committed result files, regenerated."""

from pathlib import Path

from drake_lfd.analysis.campaign_report import ablation_campaigns, comparison_table

ROOT = Path(__file__).resolve().parents[1]


def test_the_readme_ablation_table_is_the_committed_campaigns():
    campaigns = ablation_campaigns(ROOT / "benchmarks" / "results" / "steady_teacher" / "ablations")
    assert [name for name, _ in campaigns][:2] == ["full", "no-force-guard"] and len(campaigns) >= 8
    assert comparison_table(campaigns) in (ROOT / "README.md").read_text()
