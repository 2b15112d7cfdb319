#!/usr/bin/python3
"""Benchmarks of the front ends over many logs (run by ./bench.sh; medians over repeats,
ratios within one run, as the machine is shared):

1. `proxima batch estimate` of LOGS simulated MINUTES-minute logs on 1 worker and on 2;
2. two Python threads estimating two logs at once against one after the other (the GIL is
   released around the C++ work);
3. the Python call's overhead over the C++ job it wraps, on a 10-minute log.

Usage: python_benchmark.py --cli build/apps/cli/proxima [--logs 20] [--minutes 2]
       [--repeats 3] [--work DIR]   (PYTHONPATH must reach the built package)
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import proxima


def simulate(cli, path, minutes, seed):
    """A PID flight of `minutes` hovering and holding under the ceiling."""
    if not os.path.exists(path):
        subprocess.run([cli, "simulate", "-T", str(60 * minutes), "--seed", str(seed), "-o", path],
                       check=True, capture_output=True)
    return path


def timed(work):
    start = time.perf_counter()
    work()
    return time.perf_counter() - start


def spread(samples):
    """median [min, max] of a list of seconds."""
    return f"{statistics.median(samples):7.2f} s [{min(samples):.2f}, {max(samples):.2f}]"


def batch(cli, logs_dir, out, repeats, extra, label):
    """1 worker against 2. With tuning, one worker's tuner already fits its three force
    models in threads (both cores busy part of the time); 2 workers tune one model
    family each in one thread."""
    times = {1: [], 2: []}
    for _ in range(repeats):  # interleaved, so drift of the machine hits both alike
        for workers in (1, 2):
            times[workers].append(timed(lambda: subprocess.run(
                [cli, "batch", "estimate", logs_dir, "-o", out, "--no-resume", "-q", "-j",
                 str(workers), *extra], check=True, capture_output=True)))
    serial, parallel = statistics.median(times[1]), statistics.median(times[2])
    print(f"  batch {label}, 1 worker   {spread(times[1])}")
    print(f"  batch {label}, 2 workers  {spread(times[2])}")
    print(f"  speed-up               {serial / parallel:.2f}x (aim >= 1.8x on 2 cores)")


def threads(paths, repeats):
    """The estimator alone (no tuning, whose own threads would blur the GIL's share)."""
    one_by_one, together = [], []

    def both_in_threads():
        workers = [threading.Thread(target=proxima.estimate, args=(p,), kwargs={"tune": False})
                   for p in paths]
        for w in workers:
            w.start()
        for w in workers:
            w.join()

    for _ in range(repeats):
        one_by_one.append(timed(lambda: [proxima.estimate(p, tune=False) for p in paths]))
        together.append(timed(both_in_threads))
    print(f"  2 logs, one by one     {spread(one_by_one)}")
    print(f"  2 logs, 2 threads      {spread(together)}")
    print(f"  speed-up               "
          f"{statistics.median(one_by_one) / statistics.median(together):.2f}x (aim >= 1.8x)")


def overhead(path, repeats):
    fractions = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = proxima.estimate(path)
        total = time.perf_counter() - start
        fractions.append((total - result.wall_time) / result.wall_time)
    print(f"  10-minute log          C++ job {result.wall_time:.2f} s, {result.rows} rows")
    print(f"  Python overhead        median {100 * statistics.median(fractions):.2f} % "
          f"[{100 * min(fractions):.2f}, {100 * max(fractions):.2f}] (aim < 2 %)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", required=True)
    parser.add_argument("--logs", type=int, default=20)
    parser.add_argument("--minutes", type=float, default=2.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "proxima-bench"))
    args = parser.parse_args()
    logs_dir = os.path.join(args.work, "logs")
    os.makedirs(logs_dir, exist_ok=True)
    print(f"python_benchmark: {args.logs} logs of {args.minutes:g} min, {args.repeats} repeats, "
          f"{os.cpu_count()} cores")
    paths = [simulate(args.cli, os.path.join(logs_dir, f"flight{i:02d}.csv"), args.minutes, i + 1)
             for i in range(args.logs)]
    batch(args.cli, logs_dir, os.path.join(args.work, "out"), args.repeats, [], "tuned")
    batch(args.cli, logs_dir, os.path.join(args.work, "out"), args.repeats, ["--tune", "none"],
          "preset")
    threads(paths[:2], args.repeats)
    long_log = simulate(args.cli, os.path.join(args.work, "ten_minutes.csv"), 10, 99)
    overhead(long_log, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
