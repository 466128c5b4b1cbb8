"""Benchmark: 1,000 damaged copies (cut at a random byte, a bit flipped, or 1-8 bytes overwritten)
of a small recording in each storage (ROS1 .bag, sqlite3 .db3, MCAP), each loaded with
`load_demonstration`: refused with one DemoFormatError naming the copy, or read as exactly the
original. Silent changes and tracebacks are defects; the target is 0 of each.

    python benchmarks/corrupt_copies.py [--copies 1000] [--out benchmarks/results/corruption]
"""

import argparse
import json
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "io"))

from corruption import STORAGES, damaged_copy_verdicts  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--copies", type=int, default=1000, help="in all, split over the storages")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/corruption"))
    args = parser.parse_args()
    rows, defects = [], []
    started = time.perf_counter()
    for k, storage in enumerate(STORAGES):
        n = args.copies // len(STORAGES) + (k < args.copies % len(STORAGES))
        with tempfile.TemporaryDirectory() as folder:
            verdicts = damaged_copy_verdicts(folder, storage, n, args.seed + k)
        counts = Counter("defect" if v.startswith("DEFECT") else v for _, v in verdicts)
        kinds = Counter(what.split(" ")[0] for what, _ in verdicts)
        rows.append({"storage": storage, "copies": n, "refused": counts["refused"], "exact": counts["exact"],
                     "defects": counts["defect"], "cuts": kinds["cut"], "bit flips": kinds["bit"],
                     "overwritten bytes": kinds["bytes"]})
        defects += [{"storage": storage, "damage": what, "verdict": v} for what, v in verdicts if v.startswith("DEFECT")]
    seconds = time.perf_counter() - started
    lines = ["| storage | copies | refused | read exactly | defects | cut | bit flipped | bytes overwritten |",
             "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['storage']} | {r['copies']} | {r['refused']} | {r['exact']} | {r['defects']} | {r['cuts']} | "
              f"{r['bit flips']} | {r['overwritten bytes']} |" for r in rows]
    text = "\n".join(lines) + f"\n\n{args.copies} copies in {seconds:.1f} s, seed {args.seed}.\n"
    print(text)
    for d in defects:
        print(d)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "corrupt_copies.md").write_text(text)
    (args.out / "corrupt_copies.json").write_text(json.dumps({"rows": rows, "defects": defects, "seconds": seconds,
                                                              "seed": args.seed}, indent=1))
    return 1 if defects else 0


if __name__ == "__main__":
    sys.exit(main())
