"""Where a campaign's episodes run: a local process pool (the default; one worker runs them in
this process) or Ray (app/campaign_ray.py). Either yields each episode's record (`run_spec`) as
it finishes, in whatever order they finish.
"""

import dataclasses as dc
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

from drake_lfd.app.campaign import run_spec
from drake_lfd.errors import CampaignError, ConfigError

BACKENDS = ("local", "ray")


def iter_episodes(spec, episodes, backend="local", workers=None, address=None):
    """Runs `episodes` (EpisodeSpecs of the CampaignSpec `spec`) on `backend` with `workers`
    processes (default: the machine's cores; Ray: the cluster's CPUs when `address` is given)
    and yields their records as they finish. The skill's path is made absolute for the workers.
    Bad arguments (and a missing Ray) raise here, before anything runs."""
    spec = dc.replace(spec, skill=str(Path(spec.skill).resolve()))
    if backend == "local":
        if address is not None:
            raise ConfigError("--address: only with --backend ray")
        return _local(spec, episodes, workers or os.cpu_count() or 1)
    if backend == "ray":
        from drake_lfd.app.campaign_ray import iter_ray_episodes, require_ray

        require_ray()
        return iter_ray_episodes(spec, episodes, workers, address)
    raise ConfigError(f"--backend: expected one of {', '.join(BACKENDS)}, got {backend!r}")


def _local(spec, episodes, workers):
    if workers == 1:
        for episode in episodes:
            yield run_spec(spec, episode)
        return
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(run_spec, spec, episode) for episode in episodes]
        try:
            for future in as_completed(futures):
                yield future.result()
        except BrokenProcessPool:
            raise CampaignError("a worker process died (killed, or out of memory): the episodes that "
                                "finished are kept; run the same command with --resume for the rest") from None
        finally:  # interrupted: nothing new starts
            for future in futures:
                future.cancel()
