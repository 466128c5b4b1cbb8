"""A campaign's episodes on Ray (the optional extra `drake-lfd[ray]`): on the cluster at an
address, or on a local cluster started here with `workers` CPUs (default: the machine's cores)
and shut down at the end. Each episode is one task of one CPU, retried by Ray if its worker
is lost. The nodes of a remote cluster need drake-lfd installed and the skill file at the same
path (a shared folder).
"""

import os

from drake_lfd.app.campaign import run_spec
from drake_lfd.errors import ConfigError


def require_ray():
    """The ray module; ConfigError if it is not installed."""
    try:
        import ray
    except ImportError:
        raise ConfigError("--backend ray: Ray is not installed (pip install 'drake-lfd[ray]')") from None
    return ray


def start_local_cluster(workers=None):
    """Starts the local Ray cluster a campaign runs on: `workers` CPUs (default: the machine's
    cores), no dashboard, the workers at normal priority. (Ray nices its workers to 15 by
    default: beside any other load on the machine, its own daemons included, they then ran an
    episode 10-15x slower than the process pool's. A campaign's workers are the job.)"""
    require_ray().init(num_cpus=workers or os.cpu_count() or 1, include_dashboard=False, log_to_driver=False,
                       _system_config={"worker_niceness": 0})


def iter_ray_episodes(spec, episodes, workers=None, address=None):
    """Yields the episodes' records as their tasks finish."""
    ray = require_ray()
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    started = not ray.is_initialized()
    if started and address:
        ray.init(address=address, log_to_driver=False)
    elif started:
        start_local_cluster(workers)
    task = ray.remote(num_cpus=1, max_retries=3)(run_spec)
    spec_ref = ray.put(spec)
    pending = [task.remote(spec_ref, episode) for episode in episodes]
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
