"""./bench.sh's table (test/benchmarks/bench_table.py): one row per benchmark."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "benchmarks"))
import bench_table  # noqa: E402


def test_a_benchmark_with_repetitions_is_one_row_its_median():
    def repetition(seconds):
        return {"name": "BM_Fit/repeats:3", "run_name": "BM_Fit/repeats:3",
                "run_type": "iteration", "real_time": seconds, "time_unit": "s"}

    def aggregate(kind, seconds):
        return {"name": f"BM_Fit/repeats:3_{kind}", "run_name": "BM_Fit/repeats:3",
                "run_type": "aggregate", "aggregate_name": kind, "real_time": seconds,
                "time_unit": "s"}

    report = {"benchmarks": [
        repetition(1.0), repetition(3.0), repetition(2.0),
        aggregate("mean", 2.0), aggregate("median", 2.0), aggregate("stddev", 1.0),
        {"name": "BM_Step", "run_name": "BM_Step", "run_type": "iteration", "real_time": 9.0,
         "time_unit": "us", "median_us": 4.0, "p99_us": 7.5},
        {"name": "BM_Plain", "run_type": "iteration", "real_time": 0.5, "time_unit": "ms"},
    ]}
    assert list(bench_table.rows(report)) == [
        ("BM_Fit/repeats:3", 2.0, None, "s"),
        ("BM_Step", 4.0, 7.5, "us"),
        ("BM_Plain", 0.5, None, "ms"),
    ]
