"""Where a campaign runs does not change it: the same spec gives the same episodes, record for
record (all but the wall time), on the local process pool and on a local 2-CPU Ray cluster;
results.json keeps every finished episode through a Ctrl-C, and --resume runs only the rest."""

import dataclasses as dc
import json

import pytest

from drake_lfd.analysis.campaign_folder import run_campaign_to_folder
from drake_lfd.app.campaign_spec import CampaignSpec
from drake_lfd.cli import main
from drake_lfd.errors import ConfigError



def _records(folder):
    document = json.loads((folder / "results.json").read_text())
    return document, [{key: value for key, value in e.items() if key != "wall_time"} for e in document["episodes"]]


@pytest.fixture(scope="module")
def spec(shipped_skill_file):
    """Short real episodes: 2.5 s of simulated time reaches the plate's and the block's touch of
    the stack (about 1.7 s)."""
    return CampaignSpec(skill=str(shipped_skill_file), episodes=3, objects=["plate", "wooden_block"], seed=3,
                        max_time=2.5)


@pytest.fixture(scope="module")
def local_run(spec, tmp_path_factory):
    folder = tmp_path_factory.mktemp("local")
    run_campaign_to_folder(spec, folder, backend="local", workers=2)
    return folder


def test_the_local_pool_and_ray_give_the_same_episodes(spec, local_run, tmp_path):
    run_campaign_to_folder(spec, tmp_path, backend="ray", workers=2)
    local, local_records = _records(local_run)
    ray, ray_records = _records(tmp_path)
    assert [r["index"] for r in ray_records] == [0, 1, 2] and ray["complete"]
    assert ray_records == local_records
    assert any(r["true_touch_s"] is not None for r in local_records)  # the episodes reached contact
    assert {key: ray[key] for key in ("spec", "skill", "code")} == {key: local[key] for key in ("spec", "skill", "code")}


class _Interrupt:
    """A progress wrapper that raises KeyboardInterrupt (Ctrl-C) after `after` finished episodes."""

    def __init__(self, after):
        self.after, self.totals = after, []

    def __call__(self, stream, total):
        self.totals.append(total)
        for n, record in enumerate(stream, 1):
            yield record
            if n == self.after:
                raise KeyboardInterrupt


def test_ctrl_c_keeps_the_finished_episodes_and_resume_runs_only_the_rest(spec, local_run, tmp_path):
    with pytest.raises(KeyboardInterrupt):
        run_campaign_to_folder(spec, tmp_path, workers=1, progress=_Interrupt(after=1))
    document, records = _records(tmp_path)
    assert not document["complete"] and [r["index"] for r in records] == [0]
    assert not (tmp_path / "campaign.md").exists()
    # Mark the finished episode: a resume that ran it again would overwrite the mark.
    document["episodes"][0]["wall_time"] = -1.0
    (tmp_path / "results.json").write_text(json.dumps(document))
    progress = _Interrupt(after=None)
    run_campaign_to_folder(spec, tmp_path, workers=2, resume=True, progress=progress)
    assert progress.totals == [2]  # only the two missing episodes ran
    resumed, resumed_records = _records(tmp_path)
    assert resumed["complete"] and resumed["episodes"][0]["wall_time"] == -1.0
    assert resumed_records == _records(local_run)[1]  # the merged results are the full run's
    assert (tmp_path / "campaign.md").exists()


def test_a_lost_worker_keeps_the_finished_episodes_and_resume_runs_the_rest(spec, local_run, tmp_path):
    import multiprocessing
    import os
    import signal

    from drake_lfd.errors import CampaignError

    def kill_a_worker(stream, total):
        for n, record in enumerate(stream, 1):
            yield record
            if n == 1:  # one episode in: a worker process dies (SIGKILL: as the OOM killer does)
                os.kill(multiprocessing.active_children()[0].pid, signal.SIGKILL)

    with pytest.raises(CampaignError, match="a worker process died.*--resume"):
        run_campaign_to_folder(spec, tmp_path, workers=2, progress=kill_a_worker)
    document, records = _records(tmp_path)
    assert not document["complete"] and 1 <= len(records) < 3
    assert records == [r for r in _records(local_run)[1] if r["index"] in {e["index"] for e in records}]
    run_campaign_to_folder(spec, tmp_path, workers=1, resume=True)
    assert _records(tmp_path)[1] == _records(local_run)[1]


def test_resume_refuses_another_spec_another_skill_or_no_results(spec, local_run, tmp_path, capsys):
    with pytest.raises(ConfigError, match=r"results.json: made by another campaign spec, cannot resume: "
                                          r"seed 4 here, 3 in the file"):
        run_campaign_to_folder(dc.replace(spec, seed=4), local_run, resume=True)
    other_skill = tmp_path / "skill.npz"
    other_skill.write_bytes(open(spec.skill, "rb").read())
    with pytest.raises(ConfigError, match="made by another campaign spec.*skill"):
        run_campaign_to_folder(dc.replace(spec, skill=str(other_skill)), local_run, resume=True)
    document = json.loads((local_run / "results.json").read_text())
    copy = tmp_path / "copy"
    copy.mkdir()
    (copy / "results.json").write_text(json.dumps(dict(document, skill=dict(document["skill"], sha256="0" * 64))))
    with pytest.raises(ConfigError, match="results.json: made with another skill file"):
        run_campaign_to_folder(spec, copy, resume=True)
    assert main(["campaign", "--skill", spec.skill, "--resume", "-o", str(tmp_path / "empty")]) == 2
    assert "empty/results.json: no such campaign results file" in capsys.readouterr().err
    assert main(["campaign", "--skill", spec.skill, "--address", "x:1", "-o", str(tmp_path / "e2")]) == 2
    assert "--address: only with --backend ray" in capsys.readouterr().err
    assert not (tmp_path / "e2").exists() and not (tmp_path / "empty").exists()  # nothing written
    # The refused resumes left the results as they were.
    assert json.loads((local_run / "results.json").read_text()) == document


def test_resume_reads_a_file_written_before_a_spec_field_existed(spec, local_run, tmp_path):
    """A results.json whose spec lacks a field added since (command_interface) resumes as that
    field's default, and refuses a spec that sets it otherwise."""
    from drake_lfd.station.scenario import ROBOT_DRIVER

    document = json.loads((local_run / "results.json").read_text())
    del document["spec"]["command_interface"]
    document["episodes"] = document["episodes"][:2]
    (tmp_path / "results.json").write_text(json.dumps(document))
    with pytest.raises(ConfigError, match="cannot resume: command_interface"):
        run_campaign_to_folder(dc.replace(spec, command_interface=ROBOT_DRIVER), tmp_path, resume=True)
    progress = _Interrupt(after=None)
    run_campaign_to_folder(spec, tmp_path, workers=1, resume=True, progress=progress)
    assert progress.totals == [1] and _records(tmp_path)[1] == _records(local_run)[1]
