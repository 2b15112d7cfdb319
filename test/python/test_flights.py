"""proxima.simulate and proxima.experiment against the command line: the same flights (the
logs bit for bit), the same reports and tables."""

import csv

import numpy as np
import pytest

import proxima
import proxima.experiment
from conftest import read_csv_columns, run_cli

PROFILE = {"hover_time": 1, "climb_time": 2, "settle_time": 1, "duration": 5}
PROFILE_FLAGS = ["--hover-time", 1, "--climb-time", 2, "--settle-time", 1, "-T", 5]


def report_lines(text):
    """A report without its solver-time lines (they differ run to run)."""
    return [l for l in text.splitlines() if "median" not in l]


@pytest.mark.parametrize(
    "flags, options",
    [
        (["--seed", 3, "-d", 0.06], {"seed": 3, "ceiling_distance": 0.06}),
        (["--controller", "force-nmpc", "--switch-time", 1, "--mocap-latency", 0.012],
         {"controller": "force-nmpc", "switch_time": 1, "mocap_latency": 0.012}),
        (["--ceiling-model", "stress", "--force-step", 0, 0, -1, "--force-step-time", 2,
          "--mass", 1.6], {"ceiling_model": "stress", "force_step": [0, 0, -1],
                           "force_step_time": 2, "mass": 1.6}),
        (["--controller", "force-nmpc", "--switch-time", 1, "-d", 0.005, "--nmpc-force",
          "proximity", "--nmpc-alpha", 1.2, "--delay-compensation"],
         {"controller": "force-nmpc", "switch_time": 1, "ceiling_distance": 0.005,
          "nmpc_force": "proximity", "nmpc_alpha": 1.2, "delay_compensation": True}),
    ],
    ids=["pid", "force-nmpc-latency", "stress-step-mass", "proximity-compensated"],
)
def test_simulate_flies_the_command_lines_flight(tmp_path, flags, options):
    out = tmp_path / "flight.csv"
    cli = run_cli("simulate", *PROFILE_FLAGS, *flags, "-o", out)
    flight = proxima.simulate(**PROFILE, **options)
    on_disk = read_csv_columns(out)
    assert flight.log.columns == list(on_disk)
    for name, values in on_disk.items():
        np.testing.assert_array_equal(flight.log[name], values, err_msg=name)
    printed = report_lines(cli.stdout)
    assert printed[-1].startswith("  log ")
    assert report_lines(str(flight)) == printed[:-1]
    assert flight.summary["mocap_frames"] > 0


def test_flight_options_are_checked():
    with pytest.raises(ValueError, match="unknown controller 'lqr'"):
        proxima.simulate(controller="lqr")
    with pytest.raises(ValueError, match="must be > 0"):
        proxima.simulate(duration=-1)
    with pytest.raises(TypeError, match="unknown option 'speed'"):
        proxima.simulate(speed=1)
    with pytest.raises(ValueError, match="unknown NMPC force prediction 'linear'"):
        proxima.simulate(nmpc_force="linear")
    with pytest.raises(ValueError, match="the pid flight has no force estimator"):
        proxima.simulate(delay_compensation=True)


def read_table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_the_ceiling_experiment_writes_what_the_command_line_writes(tmp_path):
    common = ["--distances", "0.06", "--seeds", 1, "--controllers", "pid,force-nmpc",
              "--no-figures", "-q", *PROFILE_FLAGS[:-2], "-T", 6]
    run_cli("experiment", "ceiling", *common, "-o", tmp_path / "cli")
    study = proxima.experiment.ceiling(distances=[0.06], seeds=1,
                                       controllers=["pid", "force-nmpc"],
                                       output_dir=str(tmp_path / "py"),
                                       **dict(PROFILE, duration=6))
    cli_runs, py_runs = read_table(tmp_path / "cli" / "runs.csv"), read_table(
        tmp_path / "py" / "runs.csv")
    timing = {"nmpc_median_s", "nmpc_p99_s", "nmpc_max_s", "mhe_median_s", "mhe_p99_s",
              "mhe_max_s"}
    assert [{k: v for k, v in r.items() if k not in timing} for r in cli_runs] == \
        [{k: v for k, v in r.items() if k not in timing} for r in py_runs]
    for row in cli_runs:  # the logs, flight by flight
        assert (tmp_path / "cli" / row["log"]).read_bytes() == \
            (tmp_path / "py" / row["log"]).read_bytes()
    # The returned tables hold the same numbers.
    runs = study.runs
    for row in cli_runs:
        match = runs[(runs.controller == row["controller"]) & (runs.variant == row["variant"])]
        assert float(row["mean_position_error_m"]) == pytest.approx(
            match.mean_position_error.iloc[0], rel=1e-5, abs=1e-12)
    assert set(study.aggregates.controller) == {"pid", "force-nmpc"}
    assert "| variant | controller | distance |" in study.summary


def test_the_monte_carlo_counts_as_the_command_line(tmp_path):
    run_cli("experiment", "monte-carlo", "--draws", 3, "--seed", 4, "--no-figures",
            *PROFILE_FLAGS[:-2], "-T", 6, "-o", tmp_path / "cli")
    study = proxima.experiment.monte_carlo(draws=3, seed=4, failure_logs=True,
                                           **dict(PROFILE, duration=6))
    flights = read_table(tmp_path / "cli" / "flights.csv")
    # The log of each flight that did not hold, with its contact in it.
    failed = study.flights[study.flights.outcome != "holds"]
    assert len(failed) > 0
    assert all(log is None for log in study.flights[study.flights.outcome == "holds"].log)
    assert all(len(log) > 100 and log["contact"].max() > 0 for log in failed.log)
    assert [f["outcome"] for f in flights] == list(study.flights.outcome)
    assert [f["controller"] for f in flights] == list(study.flights.controller)
    assert (tmp_path / "cli" / "summary.md").read_text() == study.summary
    rates = study.rates.set_index("controller")
    for controller in ("pid", "force-nmpc"):
        mine = [f for f in flights if f["controller"] == controller]
        holds = sum(f["outcome"] == "holds" for f in mine) / len(mine)
        assert rates.loc[controller, "holds"] == pytest.approx(holds)
