#!/usr/bin/env python3
"""Throughput of gmi from Python (docs/python.md, "Measured").

  1. Model.synthesize_many in motions per second per core (CPU seconds of the process, so the
     figure holds on a loaded machine) at N = 26 (the Bandai walks, gait: foot locking) and
     N = 69 (the procedural reach), into arrays and into BVH files, on 1 and 2 threads; against
     the CLI run once per motion (`gmi synth MODEL --at c -o f.bvh`: process start, model load,
     synthesis, BVH write), its CPU seconds from the children's rusage.
  2. gmi.dask on a LocalCluster of 1 and of 2 worker processes (1 thread each), both started
     first and the runs alternating between them (--repeat times): the wall time of the same
     motions into BVH files, after a warm-up that loads the model on every worker, and the
     workers' CPU seconds; the scheduler's per-task overhead from chunk = 1 against the default
     chunks on 1 worker.

Run from the repository (Release tree built):
  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_bench.py \\
      --gmi build/release/apps/gmi/gmi --data ../shared/data/mocap/bandai-namco-research-motiondataset
Writes its models and files under --work (default out/bench-python) and prints a Markdown table.
"""

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import time

import numpy as np

import gmi
import gmi.dask


def sh(*args):
    subprocess.run([str(a) for a in args], check=True, stdout=subprocess.DEVNULL)


def models(gmi_exe, data, work):
    reach = os.path.join(work, "reach69.gmi")
    if not os.path.exists(reach):
        sh(gmi_exe, "generate", "reach", "--samples", 69, "--seed", 1, "-q", "-o",
           os.path.join(work, "reach69"))
        sh(gmi_exe, "build", os.path.join(work, "reach69", "reach.toml"), "-o", reach, "-q")
    walk = os.path.join(work, "walk.gmi")
    if not os.path.exists(walk):
        demo = os.path.join(work, "walkdemo")
        sh(gmi_exe, "demo", "--walk", "--modes", "trend", "-q", "--data", data, "-o", demo)
        sh(gmi_exe, "build", os.path.join(demo, "walk.toml"), "-o", walk, "-q")
    return {"walk": walk, "reach": reach}


def controls(model, count, seed=1):
    return np.random.default_rng(seed).uniform(model.lower, model.upper,
                                               size=(count, model.dimension))


def cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w, time.process_time() - c, out


def bench_many(name, path, gmi_exe, work, count, cli_count):
    model = gmi.Model.load(path)
    C = controls(model, count)
    rows = []
    model.synthesize_many(C[:4], threads=1)  # warm-up
    for threads in (1, 2):
        wall, cpu, b = timed(lambda: model.synthesize_many(C, threads=threads))
        rows.append((name, model.samples, "synthesize_many -> arrays", threads, count, wall, cpu,
                     float(np.mean(b.frames))))
        folder = os.path.join(work, "files-" + name)
        shutil.rmtree(folder, ignore_errors=True)
        wall, cpu, b = timed(lambda: model.synthesize_many(C, threads=threads, folder=folder))
        rows.append((name, model.samples, "synthesize_many -> BVH files", threads, count, wall,
                     cpu, float(np.mean(b.frames))))
    out = os.path.join(work, "cli-" + name)
    os.makedirs(out, exist_ok=True)
    c0, w0 = cpu_children(), time.perf_counter()
    for i, c in enumerate(C[:cli_count]):
        sh(gmi_exe, "synth", path, "--at", ",".join(repr(float(x)) for x in c), "-o",
           os.path.join(out, "m{}.bvh".format(i)))
    rows.append((name, model.samples, "gmi synth once per motion", 1, cli_count,
                 time.perf_counter() - w0, cpu_children() - c0, float("nan")))
    return rows


def worker_cpus(client):
    """CPU seconds (user + system) of each worker process so far."""
    def cpu():
        r = resource.getrusage(resource.RUSAGE_SELF)
        return r.ru_utime + r.ru_stime
    return client.run(cpu)


def cpu_since(before, after):
    return {k: after[k] - before.get(k, 0) for k in after}


def bench_dask(path, work, count, repeat):
    """LocalClusters of 1 and 2 workers side by side, runs alternating between them `repeat`
    times (so that both see the same load), then the scheduler's overhead per task."""
    from distributed import Client, LocalCluster
    model = gmi.Model.load(path)
    C = controls(model, count, seed=2)
    clusters = {}
    try:
        for workers in (1, 2):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=":0")
            clusters[workers] = (cluster, Client(cluster))
        folder = {w: os.path.join(work, "dask-{}".format(w)) for w in (1, 2)}
        for w, (_, client) in clusters.items():
            # Warm-up: every worker imports gmi and loads the model.
            gmi.dask.synthesize(path, C[:4 * w], folder=folder[w], chunk=1, client=client)
        runs = {1: [], 2: []}
        for _ in range(repeat):
            for w, (_, client) in clusters.items():
                cpu0 = worker_cpus(client)
                r = gmi.dask.synthesize(path, C, folder=folder[w], client=client)
                cpu = cpu_since(cpu0, worker_cpus(client))
                assert not r.failed, r.errors
                runs[w].append({"wall": r.seconds, "worker_cpu": sum(cpu.values()),
                                "busiest_worker_cpu": max(cpu.values()), "tasks": r.tasks,
                                "load": os.getloadavg()[0]})
        rows = {"runs": runs}
        # The scheduler's cost per task: chunk = 1 against the default chunks on 1 worker, in wall
        # seconds and in CPU seconds of the client (which runs the LocalCluster's scheduler) and
        # the worker.
        client = clusters[1][1]
        n = min(count, 200)
        cost = []
        for chunk in (None, 1):
            c0, w0 = time.process_time(), worker_cpus(client)
            t = gmi.dask.synthesize(path, C[:n], folder=folder[1], chunk=chunk, client=client)
            cost.append((t.seconds, time.process_time() - c0 +
                         sum(cpu_since(w0, worker_cpus(client)).values()), t.tasks))
        extra = cost[1][2] - cost[0][2]
        rows["overhead_per_task"] = (cost[1][0] - cost[0][0]) / extra
        rows["overhead_cpu_per_task"] = (cost[1][1] - cost[0][1]) / extra
        rows["overhead_items"] = n
        return rows
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--gmi", default="build/release/apps/gmi/gmi")
    ap.add_argument("--data", default="../shared/data/mocap/bandai-namco-research-motiondataset")
    ap.add_argument("--work", default="out/bench-python")
    ap.add_argument("--count", type=int, default=400, help="motions per synthesize_many run")
    ap.add_argument("--cli-count", type=int, default=40, help="gmi synth runs per model")
    ap.add_argument("--dask-count", type=int, default=3000, help="motions per Dask run (reach)")
    ap.add_argument("--repeat", type=int, default=3, help="Dask runs per cluster, alternating (3)")
    ap.add_argument("--only", choices=["many", "dask"], help="run one part only")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    load0 = os.getloadavg()[0]
    paths = models(args.gmi, args.data, args.work)
    rows = []
    for name in ("walk", "reach") if args.only != "dask" else ():
        rows += bench_many(name, paths[name], args.gmi, args.work, args.count, args.cli_count)
    if rows:
        print("| model | N | path | threads | motions | wall s | CPU s | motions/s (wall) | "
              "motions/s per core (CPU) | mean frames |")
        print("|---|---|---|---|---|---|---|---|---|---|")
    for name, n, what, threads, count, wall, cpu, frames in rows:
        print("| {} | {} | {} | {} | {} | {:.2f} | {:.2f} | {:.0f} | {:.0f} | {:.0f} |".format(
            name, n, what, threads, count, wall, cpu, count / wall, count / cpu, frames))
    dask = {}
    if args.only != "many":
        dask = bench_dask(paths["reach"], args.work, args.dask_count, args.repeat)
        print()
        print("| run | Dask workers | motions | tasks | wall s | motions/s | workers' CPU s | "
              "busiest worker's CPU s | load average |")
        print("|---|---|---|---|---|---|---|---|---|")
        ratios = []
        for k in range(args.repeat):
            for w in (1, 2):
                d = dask["runs"][w][k]
                print("| {} | {} | {} | {} | {:.2f} | {:.0f} | {:.2f} | {:.2f} | {:.1f} |".format(
                    k + 1, w, args.dask_count, d["tasks"], d["wall"], args.dask_count / d["wall"],
                    d["worker_cpu"], d["busiest_worker_cpu"], d["load"]))
            ratios.append(dask["runs"][1][k]["wall"] / dask["runs"][2][k]["wall"])
        print()
        print("Dask speed-up 2 workers / 1 (wall, per run): {}; median {:.2f}x".format(
            ", ".join("{:.2f}x".format(r) for r in ratios), float(np.median(ratios))))
        print("scheduler overhead per task: {:.2f} ms wall, {:.2f} ms CPU (client, scheduler "
              "and worker; chunk=1 against the default chunks, {} items, 1 worker)".format(
                  1000 * dask["overhead_per_task"], 1000 * dask["overhead_cpu_per_task"],
                  dask["overhead_items"]))
    print("load average: {:.2f} at the start, {:.2f} at the end ({} cores)".format(
        load0, os.getloadavg()[0], os.cpu_count()))
    with open(os.path.join(args.work, "python_bench.json"), "w") as f:
        json.dump({"rows": rows, "dask": dask}, f, indent=1, default=str)


if __name__ == "__main__":
    sys.exit(main())
