"""``o2ca2 main``: the README's main job.

1. compile every IDL file of the project (the generated modules must match the IDL);
2. run the deployment's headless scenario: ``o2ca2 launch deployments/uris.yaml --headless``
   brings up the whole architecture on three simulated hosts, runs the fixed scenario defined by
   the deployment file (objects marked ``scenario: true``) and stops once its report is written.

``--compile-only`` stops after step 1. The framework knows nothing of the robot: what the scenario
does is the deployment's business.
"""

from __future__ import annotations

import argparse
from pathlib import Path

DEFAULT_DEPLOYMENT = Path("deployments") / "uris.yaml"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("main", help="run the project's main job")
    parser.add_argument("--root", type=Path, default=Path.cwd(), help="project root")
    parser.add_argument(
        "--deployment",
        type=Path,
        default=None,
        help="deployment file (default: deployments/uris.yaml)",
    )
    parser.add_argument("--compile-only", action="store_true", help="only compile the IDL")
    parser.add_argument("--base-port", type=int, help="local routers on BASE_PORT + host index")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from o2ca2.compiler import compile_tree

    written = compile_tree(args.root / "idl")
    print(f"{len(written)} module(s) generated from {args.root / 'idl'}")
    if args.compile_only:
        return 0
    from o2ca2.cli import main as cli_main

    deployment = args.deployment or args.root / DEFAULT_DEPLOYMENT
    if not deployment.is_file():
        print(f"no deployment file at {deployment}: nothing to launch")
        return 0 if args.deployment is None else 2
    argv = ["launch", str(deployment), "--headless"]
    if args.base_port is not None:
        argv += ["--base-port", str(args.base_port)]
    print("running: o2ca2 " + " ".join(argv), flush=True)
    return int(cli_main(argv) or 0)
