"""Benchmark: every object tested. (1) The stratified split (one demo of each object in the test
set): the per-object offline scores. (2) Leave one object out: train on the demos of four objects,
test on the fifth, offline (the held-out demos' switcher accuracy against the true phases, pose
error) and in closed loop (a campaign of the held-out object only).

    python benchmarks/held_out_objects.py [--episodes 20] [--seed 0] [--work /tmp/held_out]
        [--out benchmarks/results/held_out_objects] [--demos DIR (default: the shipped demos)]
        [--failed-attempts DIR (default: the shipped ones; `none`: no failure model)]
        [--hmm-reg-covar F (the switcher's emission floor; default: the training default)]

Each skill is the quickstart's recipe (the failed attempts' failure model, `drake-lfd train
--components 15`) on its own split; a held-out object's failed attempts are left out too.
`--report-only` writes the report again from --out's files (the offline rows of its JSON, the
closed loop of its without_OBJECT/ folders: after a folder was re-made), training nothing.
"""

import argparse
import json
import sys
from pathlib import Path

from drake_lfd.analysis.campaign_folder import run_campaign_to_folder
from drake_lfd.app.campaign import summarize
from drake_lfd.app.campaign_spec import CampaignSpec
from drake_lfd.io.campaign_results import read_results
from drake_lfd.app.jobs import preprocess_bags, train_skill_file
from drake_lfd.io.tables import markdown_table
from drake_lfd.learning.evaluation import integrated_runs, object_rows
from drake_lfd.learning.skill import DEFAULT_DEMO_STACK
from drake_lfd.learning.training import TrainingConfig
from drake_lfd.paths import DEMOS_DIR, FAILED_ATTEMPTS_DIR, demo_bags
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.station.scenario import OBJECTS

OFFLINE = [("object", "object"), ("demos", "test demos"), ("online_truth", "online (truth)"),
           ("viterbi_truth", "Viterbi (truth)"), ("online_labels", "online (labels)"),
           ("position_rmse_mm", "position RMSE (mm)"), ("orientation_rmse_deg", "orientation RMSE (deg)")]


def skill_for(split_config, work, demos_dir=DEMOS_DIR, failures_dir=FAILED_ATTEMPTS_DIR,
              training=TrainingConfig(components=15)):
    """Preprocesses the demos of demos_dir (and the failed attempts of failures_dir, None: none;
    not those of a held-out object) with the split and trains the quickstart's skill on it
    -> (skill, dataset)."""
    demos = demo_bags(demos_dir)
    failures = [] if failures_dir is None else demo_bags(failures_dir)
    if split_config.test_object:
        failures = [p for p in failures if json.loads(Path(p + ".json").read_text())["object"] != split_config.test_object]
    work.mkdir(parents=True, exist_ok=True)
    result = preprocess_bags(demos, split_config, work / "dataset.npz", progress=False, failure_paths=failures)
    skill = train_skill_file(work / "dataset.npz", training, work / "skill.npz",
                             DEFAULT_DEMO_STACK)
    return skill, result.dataset


def test_rows(skill, dataset):
    return [r for r in object_rows(skill, integrated_runs(skill, dataset), dataset) if r["split"] == "test"]


def closed_loop(folder):
    """The closed-loop columns of a held-out object's campaign folder (its "all" row)."""
    _, episodes = read_results(folder / "results.json")
    row = next(r for r in summarize(episodes) if r["object"] == "all")
    return {key: row[key] for key in ("episodes", "successes", "success_rate", "wilson_lo", "wilson_hi", "failures")}


def write_report(out, stratified, held_out, episodes, seed):
    """held_out_objects.md and .json in `out`; the held-out rows' closed loop from their folders."""
    held_out = [{**row, **closed_loop(out / f"without_{row['object']}")} for row in held_out]
    text = ("# Every object tested\n\n## Stratified split (one test demo per object), offline\n\n"
            + markdown_table(stratified, OFFLINE)
            + "\n\n## Leave one object out: trained on the other four objects' demos\n\n"
            + markdown_table(held_out, [("object", "held-out object"), ("train_demos", "train demos")] + OFFLINE[1:]
                             + [("successes", "closed loop successes"), ("episodes", "episodes"),
                                ("wilson_lo", "95 % lo"), ("wilson_hi", "95 % hi"), ("failures", "failures")])
            + f"\n\nClosed loop: `drake-lfd campaign --objects OBJECT --episodes {episodes} --seed {seed}` "
              "with the held-out skill (folders without_OBJECT/).\n")
    (out / "held_out_objects.md").write_text(text)
    (out / "held_out_objects.json").write_text(json.dumps({"stratified": stratified, "leave_one_out": held_out,
                                                           "episodes": episodes, "seed": seed}, indent=1))
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--work", type=Path, default=Path("/tmp/held_out"), help="datasets and skills")
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/held_out_objects"))
    parser.add_argument("--demos", type=Path, default=DEMOS_DIR, help="the demos' folder (default: the shipped)")
    parser.add_argument("--failed-attempts", default=str(FAILED_ATTEMPTS_DIR),
                        help="the failed attempts' folder (default: the shipped; none: no failure model)")
    parser.add_argument("--hmm-reg-covar", type=float, default=TrainingConfig.hmm_reg_covar,
                        help="the switcher's emission floor (default: the training default)")
    parser.add_argument("--report-only", action="store_true", help="the report again from --out's files")
    args = parser.parse_args()
    if args.report_only:
        found = json.loads((args.out / "held_out_objects.json").read_text())
        print(write_report(args.out, found["stratified"], found["leave_one_out"], found["episodes"], found["seed"]))
        return 0
    training = TrainingConfig(components=15, hmm_reg_covar=args.hmm_reg_covar)
    failures_dir = None if args.failed_attempts == "none" else Path(args.failed_attempts)
    args.out.mkdir(parents=True, exist_ok=True)

    skill, dataset = skill_for(PreprocessConfig(split="stratified"), args.work / "stratified", args.demos, failures_dir,
                               training)
    stratified = test_rows(skill, dataset)
    held_out = []
    for name in OBJECTS:
        config = PreprocessConfig(split="leave-out-object", test_object=name)
        skill, dataset = skill_for(config, args.work / name, args.demos, failures_dir, training)
        offline = next(r for r in test_rows(skill, dataset) if r["object"] == name)
        spec = CampaignSpec(skill=str(args.work / name / "skill.npz"), objects=[name], episodes=args.episodes,
                            seed=args.seed).validate()
        run_campaign_to_folder(spec, args.out / f"without_{name}", workers=2)
        held_out.append({**offline, "train_demos": int((dataset.split == "train").sum())})
        print(name, held_out[-1], flush=True)
    print(write_report(args.out, stratified, held_out, args.episodes, args.seed))
    return 0


if __name__ == "__main__":
    sys.exit(main())
