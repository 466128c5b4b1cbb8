"""The pipeline's jobs on files, each one call for the CLI (and the quickstart):
bags -> dataset file, dataset file -> skill file, skill file -> one simulated episode's logs."""

import dataclasses as dc
from pathlib import Path

from drake_lfd.errors import DatasetFileError


def preprocess_bags(bag_paths, config, output, progress=True, failure_paths=(), topics=None, sort_stamps=False,
                    rig=None, skip_invalid=False):
    """Reads the demonstration bags (and the failed attempts' recordings, `failure_paths`; with
    `load_demonstration`'s topics and sort_stamps, checked against `rig`, a RigDescription, ours
    when None), runs the preprocessing pipeline under `config` for that rig and writes the
    aligned dataset to `output` -> PipelineResult (its dataset, and what the figures need).
    skip_invalid: a recording that cannot be read or fails the rig's checks is left out instead of
    ending the run; the dataset's header lists each one with its error (`skipped_recordings`)."""
    from tqdm import tqdm

    from drake_lfd.errors import DemoFormatError
    from drake_lfd.io.dataset_file import save_dataset
    from drake_lfd.io.rosbag.demo_bags import load_demonstration
    from drake_lfd.preprocess.pipeline import run_pipeline
    from drake_lfd.robot.rig_description import DEFAULT_RIG

    rig = (rig or DEFAULT_RIG).validate()
    skipped = []

    def read_all(paths):
        demos = []
        for path in paths:
            try:
                demos.append(load_demonstration(path, topics=topics, sort_stamps=sort_stamps, rig=rig))
            except DemoFormatError as error:
                if not skip_invalid:
                    raise
                skipped.append({"path": str(path), "error": str(error)})
        return demos

    with tqdm(bag_paths, desc="reading bags", disable=not progress) as bar:   # closed before an error prints
        demos = read_all(bar)
    failures = read_all(failure_paths)
    result = run_pipeline(demos, config, progress=progress, failures=failures, rig=rig)
    if skipped:
        result.dataset.header["skipped_recordings"] = skipped
    save_dataset(result.dataset, output)
    return result


def train_skill_file(dataset_path, config, output, demo_stack, progress=None):
    """Trains a skill on the dataset file under the TrainingConfig and writes it -> Skill.
    DatasetFileError (naming the file) when the dataset cannot be trained on."""
    from drake_lfd.io.dataset_file import load_dataset
    from drake_lfd.io.skill_file import save_skill
    from drake_lfd.learning.skill import build_skill

    dataset = load_dataset(dataset_path)
    try:
        skill = build_skill(dataset, config, progress=progress, demo_stack=tuple(demo_stack))
    except ValueError as error:
        raise DatasetFileError(f"{dataset_path}: cannot train on this dataset: {error}") from None
    save_skill(skill, output)
    return skill


def simulate_to_folder(skill_path, scenario_path, out, diagrams_out, meshcat=None):
    """One closed-loop episode of the skill file in the scenario's sim station: writes the
    closed-loop graph into diagrams_out and run.npz + run.bag into out ->
    (Run, scenario, written paths)."""
    from drake_lfd.app.diagram_export import export_diagram_graph
    from drake_lfd.app.run_loop import save_run_files
    from drake_lfd.app.sim_driver import build_episode_diagram, run_episode
    from drake_lfd.io.skill_file import load_skill
    from drake_lfd.station.scenario import load_scenario

    skill = load_skill(skill_path)
    scenario = load_scenario(scenario_path)
    graphs = export_diagram_graph(build_episode_diagram(scenario, skill)[0], diagrams_out, "closed_loop",
                                  max_depth=2)
    run = run_episode(scenario, skill, meshcat=meshcat)
    paths = save_run_files(run, out, {"scenario": dc.asdict(scenario), "skill": str(skill_path)})
    return run, scenario, [Path(p) for p in paths + graphs]
