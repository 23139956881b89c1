#!/usr/bin/env python3
"""Files per minute of `shadowvol batch` (docs/batch.md): N instanced inputs (the samples copied
round robin to N files), `silhouettes --light dir:0.3,0.4,-1`, with the embedded local cluster of
1 and 2 workers, then through --scheduler to a dask-scheduler and dask-worker processes started
separately on this machine (loopback, the way a cluster runs them), and the plain command run once
per file in a shell-like loop over the first --loop inputs for comparison. Every run starts from an
empty output folder; the scheduler and workers are started and stopped by this script (their pids).

Usage: /usr/bin/python3 bench/batch_bench.py BUILD_DIR [--inputs 200] [--loop 50] [--work DIR]
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
LIGHT = "dir:0.3,0.4,-1"


def make_inputs(folder, n):
    samples = sorted(glob.glob(os.path.join(HERE, "..", "samples", "*.step")))
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    for i in range(n):
        src = samples[i % len(samples)]
        shutil.copy(src, os.path.join(folder, "%03d_%s" % (i, os.path.basename(src))))
    return sorted(glob.glob(os.path.join(folder, "*.step")))


def timed_batch(env, args, out, n):
    shutil.rmtree(out, ignore_errors=True)
    start = time.time()
    p = subprocess.run([sys.executable, "-m", "shadowvol.batch", "silhouettes", "--light", LIGHT, "--out", out, "--quiet"] + args,
                       env=env, stderr=subprocess.PIPE, text=True)
    seconds = time.time() - start
    with open(os.path.join(out, "summary.json")) as f:
        rows = json.load(f)
    done = sum(1 for r in rows if r["status"] == "done")
    if p.returncode != 0 or done != n:
        raise SystemExit("batch_bench: %s: exit %d, %d of %d done: %s" % (" ".join(args), p.returncode, done, n, p.stderr))
    return seconds


def wait_for_workers(env, address, count):
    code = ("import sys; from distributed import Client; c = Client(sys.argv[1], timeout='30s'); "
            "c.wait_for_workers(int(sys.argv[2]), timeout=60); c.close()")
    subprocess.run([sys.executable, "-c", code, address, str(count)], env=env, check=True)


def external_cluster(env, work, workers, port):
    """dask-scheduler and dask-worker (nanny, --nworkers workers of 1 thread) on loopback."""
    sched = subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                             env=env, stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "scheduler.log"), "w"))
    address = "tcp://127.0.0.1:%d" % port
    worker = subprocess.Popen(["dask-worker", address, "--nworkers", str(workers), "--nthreads", "1", "--no-dashboard",
                               "--host", "127.0.0.1", "--local-directory", os.path.join(work, "dask-worker-space")],
                              env=env, stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "worker.log"), "w"))
    wait_for_workers(env, address, workers)
    return address, [worker, sched]


def command_loop(exe, files, out):
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    start = time.time()
    for i, f in enumerate(files):
        subprocess.run([exe, "silhouettes", f, "--light", LIGHT, "-o", os.path.join(out, "%d.step" % i),
                        "--report", os.path.join(out, "%d.json" % i)], check=True, stderr=subprocess.DEVNULL)
    return time.time() - start


def report(row):
    """One row, with the load average at its end (the machine may be shared: compare rows of a similar load)."""
    name, n, seconds = row
    print("%-44s %4d files %7.1f s %7.1f files/min  (load average after: %.1f)" % (name, n, seconds, n / seconds * 60, os.getloadavg()[0]),
          flush=True)


def main():
    a = argparse.ArgumentParser()
    a.add_argument("build")
    a.add_argument("--inputs", type=int, default=200)
    a.add_argument("--loop", type=int, default=50)
    a.add_argument("--port", type=int, default=8791)
    a.add_argument("--work", default=None)
    args = a.parse_args()
    build = os.path.abspath(args.build)
    work = os.path.abspath(args.work or os.path.join(build, "bench_batch"))
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"))
    files = make_inputs(os.path.join(work, "in"), args.inputs)
    n, rows = len(files), []
    for w in (1, 2):
        s = timed_batch(env, [os.path.join(work, "in"), "--workers", str(w)], os.path.join(work, "out_local_%d" % w), n)
        rows.append(("local cluster, --workers %d" % w, n, s))
        report(rows[-1])
    address, procs = external_cluster(env, work, 2, args.port)
    try:
        s = timed_batch(env, [os.path.join(work, "in"), "--scheduler", address], os.path.join(work, "out_scheduler"), n)
        rows.append(("--scheduler %s (2 dask-worker processes)" % address, n, s))
        report(rows[-1])
    finally:
        for p in procs:
            p.terminate()
            p.wait(timeout=30)
    if args.loop:
        k = min(args.loop, n)
        s = command_loop(os.path.join(build, "cli", "shadowvol"), files[:k], os.path.join(work, "out_loop"))
        rows.append(("shadowvol silhouettes, one process per file", k, s))
        report(rows[-1])


if __name__ == "__main__":
    main()
