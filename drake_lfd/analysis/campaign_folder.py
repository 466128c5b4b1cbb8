"""A campaign into a folder: results.json written as the episodes finish (a Ctrl-C or a lost
worker keeps every finished one; `resume` runs only the rest), then the report (campaign.md,
campaign.csv, campaign.png: analysis/campaign_report.py)."""

import dataclasses as dc
import json
from pathlib import Path

from drake_lfd.analysis.campaign_report import COLUMNS, write_campaign_report
from drake_lfd.app.campaign import draw_episodes, summarize
from drake_lfd.app.campaign_backends import iter_episodes
from drake_lfd.app.campaign_spec import spec_of_results
from drake_lfd.errors import ConfigError
from drake_lfd.io.campaign_results import RESULTS_FILE, read_results, write_results
from drake_lfd.io.provenance import environment, file_sha256, git_commit


def run_campaign_to_folder(spec, out_dir, backend="local", workers=None, address=None, resume=False,
                           progress=None):
    """Runs the CampaignSpec's episodes (all, or with `resume` those out_dir/results.json lacks)
    on `backend` and writes out_dir -> (summary rows, written paths). `progress(iterable, total)`
    wraps the stream of finished episodes."""
    from drake_lfd.io.skill_file import load_skill

    load_skill(spec.skill)  # fail here, in one line, not in every worker
    out_dir, header = Path(out_dir), results_header(spec)
    path = out_dir / RESULTS_FILE
    done = _resumable(path, header) if resume else {}
    pending = [episode for episode in draw_episodes(spec) if episode.index not in done]
    stream = iter_episodes(spec, pending, backend, workers, address)
    write_results(path, header, list(done.values()), complete=not pending)
    for record in (progress(stream, total=len(pending)) if progress else stream):
        done[record["index"]] = record
        write_results(path, header, list(done.values()), complete=len(done) == spec.episodes)
    results = [done[i] for i in sorted(done)]
    rows = summarize(results)
    return rows, [path, *write_campaign_report(out_dir, rows, COLUMNS, header, results)]


def results_header(spec):
    """results.json's header: the code's commit, the machine and libraries, the skill file's path
    and hash, the spec."""
    return {"code": git_commit(), "environment": environment(),
            "skill": {"path": spec.skill, "sha256": file_sha256(spec.skill)},
            "spec": json.loads(json.dumps(dc.asdict(spec)))}


def _resumable(path, header):
    """{index: record} of the episodes in `path`, made by the same spec and skill as `header`;
    ConfigError naming the file and what differs otherwise."""
    found, episodes = read_results(path)
    # The file's spec as this version reads it: a field added since takes its default.
    spec_found = json.loads(json.dumps(dc.asdict(spec_of_results(found))))
    differ = [f"{key} {header['spec'][key]!r} here, {spec_found.get(key)!r} in the file"
              for key in header["spec"] if spec_found.get(key) != header["spec"][key]]
    if differ:
        raise ConfigError(f"{path}: made by another campaign spec, cannot resume: {'; '.join(differ)}")
    if found["skill"].get("sha256") != header["skill"]["sha256"]:
        raise ConfigError(f"{path}: made with another skill file (sha256 {found['skill'].get('sha256')}; "
                          f"{header['skill']['path']} has {header['skill']['sha256']}), cannot resume")
    return {record["index"]: record for record in episodes}
