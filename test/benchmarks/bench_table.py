#!/usr/bin/env python3
"""Prints one table of every Google Benchmark figure that ./bench.sh measured.

Reads the JSON files the benchmark binaries wrote (--benchmark_out) and
prints, per benchmark, the median and the 99th percentile per call (from
the percentile counters where a benchmark reports them, else the median of
its repetitions or its mean time), with the machine's core count and the
commit, so that runs on different days and machines can be compared.
"""
import json
import subprocess
import sys


def rows(report):
    """(name, median, p99, unit) for each benchmark of one JSON report: a benchmark with
    repetitions by its median aggregate alone, not each repetition."""
    benchmarks = report["benchmarks"]
    aggregated = {b.get("run_name") for b in benchmarks if b.get("run_type") == "aggregate"}
    for b in benchmarks:
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") != "median":
                continue
        elif name in aggregated:
            continue
        counters = {k: v for k, v in b.items() if k.startswith(("median_", "p99_"))}
        unit = next((k[len("median_"):] for k in counters if k.startswith("median_")), None)
        if unit:
            yield name, b["median_" + unit], b.get("p99_" + unit), unit
        else:
            yield name, b["real_time"], None, b["time_unit"]


def main(paths):
    context = None
    table = []
    for path in paths:
        with open(path) as f:
            report = json.load(f)
        context = context or report["context"]
        table.extend(rows(report))
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    print(f"\n## proxima benchmarks: commit {commit}, {context['num_cpus']} cores at "
          f"{context['mhz_per_cpu']} MHz, {context['date']}\n")
    print("| benchmark | median | p99 | unit |")
    print("|---|---|---|---|")
    for name, median, p99, unit in table:
        p99_text = f"{p99:.4g}" if p99 is not None else "-"
        print(f"| {name} | {median:.4g} | {p99_text} | {unit} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: bench_table.py REPORT.json...")
    main(sys.argv[1:])
