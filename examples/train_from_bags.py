"""From demonstration bags to a saved skill: read, preprocess, train (15 pose components per
primitive), save, and check the switcher on the held-out test demos.

    python examples/train_from_bags.py [BAGS...] [-o skill.npz]     (default: data/demos/*.bag)
"""

import argparse
import glob

import numpy as np

from drake_lfd.learning.skill import build_skill
from drake_lfd.io.rosbag.demo_bags import load_demonstration
from drake_lfd.io.skill_file import load_skill, save_skill
from drake_lfd.learning.training import TrainingConfig
from drake_lfd.paths import DATA_DIR
from drake_lfd.preprocess.pipeline import preprocess_demonstrations

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("bags", nargs="*", default=sorted(glob.glob(str(DATA_DIR / "demos" / "*.bag"))))
parser.add_argument("-o", "--output", default="skill.npz")
args = parser.parse_args()

demos = [load_demonstration(path) for path in args.bags]
dataset = preprocess_demonstrations(demos)
print(f"dataset: {len(dataset.demo_names)} demos x {len(dataset.time)} samples, primitives "
      f"{' / '.join(map(str, dataset.primitive_lengths))} samples, split "
      f"{int(dataset.subset('train').sum())} train / {int(dataset.subset('test').sum())} test")

skill = build_skill(dataset, TrainingConfig(components=15))
path = save_skill(skill, args.output)
skill = load_skill(path)  # what a user of the file gets back, validated
print(f"saved {path}: HMM {skill.hmm.n_states} states x {skill.hmm.n_mixtures} mixtures over "
      f"{', '.join(skill.features.names)}; pose GMM {skill.pose_gmm.n_components} components")

# The switcher on demos it never saw: Viterbi and online (forward) decoding vs the labels.
test = dataset.subset("test")
for name, wrench, labels in zip(dataset.demo_names[test], dataset.wrench[test], dataset.labels[test]):
    x = skill.features(wrench)
    viterbi = skill.hmm.viterbi(x)[0] + 1
    online = skill.hmm.filter(x).argmax(axis=1) + 1
    print(f"test demo {name}: primitive accuracy viterbi {np.mean(viterbi == labels):.3f}, "
          f"online {np.mean(online == labels):.3f}")
