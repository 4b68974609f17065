#!/usr/bin/env python3
"""Synthesize many motions from a gmi model on a Dask cluster (gmi.dask, docs/python.md).

Runs on a LocalCluster of --workers processes on this machine, or on a real cluster with
--scheduler tcp://HOST:8786. For a real cluster: start `dask scheduler` on one machine and
`dask worker tcp://HOST:8786 --nworkers 8 --nthreads 1` on each machine (Debian:
python3-distributed); every worker needs the package gmi importable (the same build on each, or
PYTHONPATH to it) and must see the model file and the output folder at the same paths (a shared
file system), or pass --scatter to send the model to every worker instead of its path.

Examples:
  gmi generate reach -o fam && gmi build fam/reach.toml -o reach.gmi
  PYTHONPATH=build/release/python python3 examples/dask_synth.py reach.gmi --count 200 -o out/
  python3 examples/dask_synth.py reach.gmi --count 200 --store out-npz/
  python3 examples/dask_synth.py reach.gmi --controls targets.csv --scheduler tcp://head:8786 -o /shared/out
"""

import argparse
import sys
import time

import numpy as np

import gmi
import gmi.dask


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 1)[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model", help="model file from gmi build")
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--count", type=int, default=100,
                     help="random control vectors inside the model's bounds (default 100)")
    src.add_argument("--controls", help="CSV of control vectors, one per row (no header)")
    out = ap.add_mutually_exclusive_group(required=True)
    out.add_argument("-o", "--out", help="folder for the BVH files (motion_000000.bvh, ...)")
    out.add_argument("--store", help="folder for npz parts (positions, rotations, rho per chunk)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a "
                                        "LocalCluster on this machine)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (2)")
    ap.add_argument("--chunk", type=int, help="control vectors per task (default: S / (4 x "
                                              "worker threads))")
    ap.add_argument("--seed", type=int, default=1, help="seed of the random controls (1)")
    ap.add_argument("--scatter", action="store_true",
                    help="send the model to the workers instead of its path")
    args = ap.parse_args(argv)

    from distributed import Client, LocalCluster

    model = gmi.Model.load(args.model)
    if args.controls:
        C = np.loadtxt(args.controls, delimiter=",", ndmin=2)
    else:
        C = np.random.default_rng(args.seed).uniform(model.lower, model.upper,
                                                     size=(args.count, model.dimension))
    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0")
        client = Client(cluster)
    try:
        print("{}: {} control vectors on {} worker threads".format(
            model, len(C), sum(client.nthreads().values())))
        target = {"folder": args.out} if args.out else {"store": args.store}
        t = time.perf_counter()
        result = gmi.dask.synthesize(model if args.scatter else args.model, C, client=client,
                                     chunk=args.chunk, **target)
        seconds = time.perf_counter() - t
        print("{} motions in {:.2f} s ({:.1f} per second), {} tasks, {} failed".format(
            len(result) - len(result.failed), seconds, len(result) / seconds, result.tasks,
            len(result.failed)))
        for i in result.failed[:10]:
            print("  row {}: {}".format(i, result.errors[i]), file=sys.stderr)
        print("wrote {}".format(args.out or args.store))
        return 1 if result.failed else 0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    sys.exit(main())
