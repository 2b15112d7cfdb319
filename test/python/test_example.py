"""apps/examples/analyse_flight.py runs on a simulated log and on a real PX4 log: it prints
the estimate's report and draws the figure."""

import os
import subprocess
import sys

import pytest

from conftest import SHARED_ULOG

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "apps", "examples",
                      "analyse_flight.py")


def run_example(log, figure, *extra):
    result = subprocess.run([sys.executable, SCRIPT, log, "-o", str(figure), *extra],
                            capture_output=True, text=True, env=os.environ)
    assert result.returncode == 0, result.stderr
    assert figure.stat().st_size > 10000  # a drawn PNG, not an empty one
    assert open(figure, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    return result.stdout


def test_on_a_simulated_log(log, tmp_path):
    printed = run_example(log, tmp_path / "simulated.png")
    assert "proxima estimate: mhe (filter, tuned from preset default)" in printed
    assert "RMS error        fx" in printed


def test_on_a_real_px4_log(tmp_path):
    if not SHARED_ULOG:
        pytest.skip("no shared ULog given (PROXIMA_SHARED_ULOG)")
    printed = run_example(SHARED_ULOG, tmp_path / "px4.png", "--mass", "1.5")
    assert "mass 1.500 kg from the mass argument" in printed
    assert "accelerometer    ax, ay, az with a bias state" in printed
