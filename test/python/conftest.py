"""Fixtures of the Python package's tests: the proxima command line (the C++ results the
bindings must equal) and logs it simulates, once per session."""

import os
import subprocess

import pytest

CLI = os.environ.get("PROXIMA_CLI", "proxima")
SHARED_ULOG = os.environ.get("PROXIMA_SHARED_ULOG", "")


def run_cli(*arguments, check=True):
    """Runs `proxima ARGUMENTS...`; returns the completed process (text)."""
    result = subprocess.run([CLI, *map(str, arguments)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"proxima {' '.join(map(str, arguments))}: {result.stderr}")
    return result


def read_csv_columns(path):
    """A CSV with "#" metadata lines: {column: floats} (exact: shortest round trip; empty
    fields are NaN)."""
    with open(path) as f:
        lines = [line.rstrip("\n") for line in f if not line.startswith("#")]
    names = lines[0].split(",")
    columns = {n: [] for n in names}
    for line in lines[1:]:
        for name, text in zip(names, line.split(",")):
            columns[name].append(float(text) if text else float("nan"))
    return columns


@pytest.fixture(scope="session")
def logs(tmp_path_factory):
    """Three short simulated flights (PID at 16, 6, 1 cm, seeds 1-3), each with f*_true."""
    folder = tmp_path_factory.mktemp("logs")
    paths = []
    for seed, distance in ((1, 0.16), (2, 0.06), (3, 0.01)):
        path = folder / f"flight_seed{seed}.csv"
        run_cli("simulate", "-T", "5", "--seed", seed, "-d", distance, "--hover-time", "1",
                "--climb-time", "2", "--settle-time", "1", "-o", path)
        paths.append(str(path))
    return paths


@pytest.fixture(scope="session")
def log(logs):
    return logs[0]
