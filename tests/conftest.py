import glob

import pytest

from drake_lfd.paths import DATA_DIR


@pytest.fixture(scope="session")
def shipped_skill_file(tmp_path_factory):
    """The file of a skill learned from the shipped demos (11 train) and failed attempts, as the quickstart makes it."""
    from drake_lfd.learning.skill import build_skill
    from drake_lfd.io.rosbag.demo_bags import load_demonstration
    from drake_lfd.io.skill_file import save_skill
    from drake_lfd.learning.training import TrainingConfig
    from drake_lfd.preprocess.pipeline import preprocess_demonstrations

    demos = [load_demonstration(p) for p in sorted(glob.glob(str(DATA_DIR / "demos" / "*.bag")))]
    failures = [load_demonstration(p) for p in sorted(glob.glob(str(DATA_DIR / "failed_attempts" / "*.bag")))]
    dataset = preprocess_demonstrations(demos, failures=failures)
    return save_skill(build_skill(dataset, TrainingConfig(components=15)),
                      tmp_path_factory.mktemp("skill") / "skill.npz")
