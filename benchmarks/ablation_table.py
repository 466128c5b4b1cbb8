"""The README's ablation table, from the committed campaign results.

    python benchmarks/ablation_table.py benchmarks/results/ablations

Each subfolder NAME/episodes.json is a 100-episode campaign (`drake-lfd campaign --skill
report/skill.npz --episodes 100 --seed 0 --ablation NAME`); the rows come in ABLATIONS' order,
then any other folders by name.
"""

import sys

from drake_lfd.analysis.campaign_report import ablation_campaigns, comparison_table


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    print(comparison_table(ablation_campaigns(argv[0] if argv else "benchmarks/results/ablations")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
