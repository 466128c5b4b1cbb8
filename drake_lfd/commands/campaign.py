"""`drake-lfd campaign`: N randomized closed-loop episodes in parallel, and their report."""

from pathlib import Path

from drake_lfd.app.ablations import ABLATIONS
from drake_lfd.app.campaign_backends import BACKENDS
from drake_lfd.station.scenario import OBJECTS, parse_objects


def register(subparsers):
    parser = subparsers.add_parser(
        "campaign", help="randomized closed-loop episodes in parallel: success table per object",
        description="Runs a campaign spec (--config FILE, a YAML CampaignSpec: examples/campaigns/; "
                    "default: the standard campaign) with the flags given here overriding its fields. "
                    "The standard campaign moves the stack (+-3 cm x/y, +-2 cm height) and the object "
                    "(+-1 cm, +-10 deg); the controller knows the stack's x/y within 5 mm and finds "
                    "its height by contact.")
    parser.add_argument("--config", type=Path, metavar="FILE", help="campaign spec YAML (CampaignSpec)")
    parser.add_argument("--skill", type=Path, help="skill file (drake-lfd train); overrides the spec's")
    parser.add_argument("--episodes", type=int, help="number of episodes (spec default 20)")
    parser.add_argument("--objects", help="all, or a comma list of " + ", ".join(OBJECTS) + " (spec default all)")
    parser.add_argument("--seed", type=int, help="seed of the draws (spec default 0)")
    parser.add_argument("--workers", type=int, default=0,
                        help="processes (default: all cores; with --backend ray and no --address, the "
                             "local cluster's CPUs)")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local: a process pool on this machine (default); ray: Ray tasks, on the "
                             "cluster at --address or a local cluster (pip install 'drake-lfd[ray]')")
    parser.add_argument("--address", help="Ray cluster address (e.g. ray://HOST:10001 or HOST:6379); "
                                          "default: start a local cluster")
    parser.add_argument("--resume", action="store_true",
                        help="run only the episodes OUT/results.json lacks (same spec and skill: "
                             "after Ctrl-C or a lost worker)")
    parser.add_argument("--inject-miss", action="store_true", default=None,
                        help="shift every first slide beside the object, to measure the retry")
    parser.add_argument("--robot-driver", action="store_true", default=None,
                        help="pass every episode's joint command through a real Panda driver's path "
                             "(drake-franka-driver's 30 Hz low-pass, libfranka's rate limiter): the spec's "
                             "command_interface")
    parser.add_argument("--ablation", metavar="NAME[+NAME...]",
                        help="the controller with one hand rule removed or put back (several joined by '+', "
                             "applied in that order): " +
                             "; ".join(f"{name}: {text}" for name, (text, _, _) in ABLATIONS.items()))
    parser.add_argument("-o", "--out", type=Path, default=Path("runs/campaign"), help="report folder")
    parser.set_defaults(func=run)


def run(args):
    from tqdm import tqdm

    from drake_lfd.analysis.campaign_folder import run_campaign_to_folder
    from drake_lfd.analysis.campaign_report import COLUMNS
    from drake_lfd.app.campaign_spec import CampaignSpec, load_campaign_spec, with_overrides
    from drake_lfd.errors import ConfigError
    from drake_lfd.io.tables import markdown_table
    from drake_lfd.station.scenario import ROBOT_DRIVER

    spec = load_campaign_spec(args.config) if args.config else CampaignSpec()
    spec = with_overrides(spec, skill=None if args.skill is None else str(args.skill), episodes=args.episodes,
                          objects=None if args.objects is None else list(parse_objects(args.objects)),
                          seed=args.seed, inject_miss=args.inject_miss, ablation=args.ablation,
                          command_interface=ROBOT_DRIVER if args.robot_driver else None)
    if not spec.skill:
        raise ConfigError(f"{args.config or 'campaign'}: skill: no skill file (give --skill or the spec's skill)")
    if args.workers < 0:
        raise ConfigError(f"--workers: expected a number >= 0, got {args.workers}")
    rows, paths = run_campaign_to_folder(spec, args.out, backend=args.backend, workers=args.workers or None,
                                         address=args.address, resume=args.resume,
                                         progress=lambda it, total: tqdm(it, total=total, desc="episodes"))
    print(markdown_table(rows, COLUMNS))
    for path in paths:
        print(f"wrote {path}")
    return 0
