"""The models and the shipped demos are package data, found through importlib.resources.

The same lookup serves an editable install (drake_lfd/_data/* are symlinks to the top-level
models/ and data/demos/) and a wheel (which carries copies). .ci/run builds and runs the wheel.
"""

from importlib.resources import files

from drake_lfd import paths

DATA = files("drake_lfd") / "_data"


def test_models_are_package_data():
    assert (DATA / "models" / "panda" / "panda_arm.sdf").is_file()
    assert (DATA / "models" / "scenarios" / "book.yaml").is_file()
    assert (DATA / "models" / "hardware" / "default.yaml").is_file()


def test_the_15_demo_bags_are_package_data():
    demos = DATA / "demos"
    bags = sorted(p.name for p in demos.iterdir() if p.name.endswith(".bag"))
    assert len(bags) == 15
    assert all((demos / f"{name}.json").is_file() for name in bags)


def test_paths_module_points_at_the_package_data():
    assert paths.MODELS_DIR == paths.DATA_DIR / "models"
    assert paths.DEMOS_DIR == paths.DATA_DIR / "demos"
    assert str(paths.MODELS_DIR) == str(DATA / "models")
    assert (paths.MODELS_DIR / "panda" / "panda_arm.sdf").is_file()
    assert len(list(paths.DEMOS_DIR.glob("*.bag"))) == 15


def test_the_thesis_numbers_and_our_rig_are_package_data():
    assert paths.THESIS_PUBLISHED.is_file() and paths.THESIS_PUBLISHED == DATA / "thesis" / "published.yaml"
    assert (DATA / "models" / "rigs" / "scoop_rig.yaml").is_file()
