"""`drake-lfd quickstart`: the whole pipeline on the shipped demonstrations, into one report folder.

preprocess (data/demos) -> train -> evaluate -> simulate one pick (with an HTML replay) ->
compare it with the demos; then an index page. Each step is the same command a user runs.
"""

import glob
import time
from pathlib import Path

from drake_lfd.paths import DATA_DIR


def register(subparsers):
    parser = subparsers.add_parser(
        "quickstart", help="preprocess -> train -> evaluate -> simulate -> compare, on the shipped demos")
    parser.add_argument("-o", "--out", type=Path, default=Path("report"), help="report folder (default report/)")
    parser.add_argument("--scenario", type=Path, help="scenario of the pick (default: the book's)")
    parser.add_argument("--components", default="15",
                        help="pose GMM components per primitive: 15 (the thesis's best, default) or auto (BIC, slower)")
    parser.set_defaults(func=run)


def run(args):
    from drake_lfd.cli import main

    out = args.out
    demos = sorted(glob.glob(str(DATA_DIR / "demos" / "*.bag")))
    scenario = ["--scenario", str(args.scenario)] if args.scenario else []
    steps = [
        ("preprocess", ["preprocess", *demos, "-o", str(out / "dataset.npz"), "--plots", str(out / "preprocess")]),
        ("train", ["train", str(out / "dataset.npz"), "-o", str(out / "skill.npz"), "--components", args.components]),
        ("evaluate", ["evaluate", str(out / "skill.npz"), str(out / "dataset.npz"), "-o", str(out / "evaluation")]),
        ("simulate", ["simulate", "--skill", str(out / "skill.npz"), *scenario, "--out", str(out / "run"),
                      "--diagrams", str(out / "diagrams"), "--html", str(out / "run" / "replay.html")]),
        ("compare", ["compare", str(out / "run"), *demos, "-o", str(out / "compare")]),
    ]
    timings = []
    for name, argv in steps:
        print(f"\n== {name}: drake-lfd {' '.join(argv[:1] + (['...'] if len(argv) > 8 else argv[1:]))}", flush=True)
        start = time.perf_counter()
        status = main(argv)
        timings.append((name, time.perf_counter() - start, status))
        if status not in (0, 1) or (status == 1 and name != "simulate"):
            print(f"quickstart: step '{name}' failed (exit {status})")
            return status
    index = write_index(out, timings)
    print(f"\nreport: {index}")
    return 0


def write_index(out, timings):
    from drake_lfd.io.atomic import atomic_path

    lines = ["# drake-lfd quickstart report", "",
             "| step | seconds | exit |", "|---|---|---|"]
    lines += [f"| {name} | {seconds:.1f} | {status} |" for name, seconds, status in timings]
    lines += ["", "- preprocessing figures: `preprocess/`", "- the learned skill: `skill.npz`",
              "- the thesis's tables 5.1-5.4 and figures: `evaluation/`",
              "- the closed-loop pick: `run/` (run.npz, run.bag, replay.html), graphs: `diagrams/`",
              "- the pick against the demonstrations: `compare/`"]
    index = Path(out) / "README.md"
    with atomic_path(index) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
    return index
