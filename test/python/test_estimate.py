"""proxima.estimate and proxima.tune against `proxima estimate` on the same logs: the same
numbers (the CLI writes shortest round-trip decimals, so equal means bit for bit) and the
same report."""

import re
import threading

import numpy as np
import pytest

import proxima
from conftest import SHARED_ULOG, read_csv_columns, run_cli


def without_timings(report):
    """A report without what differs run to run: solve times and the tuning's seconds."""
    lines = [l for l in report.splitlines() if not l.startswith("  solve time")]
    return [re.sub(r"evaluations, [0-9.]+ s$", "evaluations, _ s", l) for l in lines]


def assert_table_equals_cli(table, csv_path):
    on_disk = read_csv_columns(csv_path)
    assert table.columns == list(on_disk)
    for name, values in on_disk.items():
        np.testing.assert_array_equal(table[name], values, err_msg=name)


@pytest.mark.parametrize(
    "cli_options, python_options",
    [
        ([], {}),
        (["--mode", "smooth", "--tune", "none"], {"mode": "smooth", "tune": False}),
        (["--estimator", "ekf", "--rate", "0"], {"estimator": "ekf", "rate": 0}),
        (["--force-model", "force-rate", "--mass", "1.5"],
         {"force_model": "force-rate", "mass": 1.5}),
        (["--drag", "0.2,0.05", "--tune", "none"], {"drag": (0.2, 0.05), "tune": False}),
    ],
    ids=["default", "smooth", "ekf-every-sample", "force-rate-mass", "given-drag"],
)
def test_estimate_equals_the_command_line(log, tmp_path, cli_options, python_options):
    out = tmp_path / "estimate.csv"
    cli = run_cli("estimate", log, "-q", "-o", out, *cli_options)
    result = proxima.estimate(log, **python_options)
    assert_table_equals_cli(result.table, out)
    printed = without_timings(cli.stdout)
    assert printed[-1].startswith("  output ")
    report = without_timings(str(result))
    if "mass" in python_options:  # where the mass came from, in each front end's words
        printed[0] = printed[0].replace("from --mass", "from the mass argument")
    assert report == printed[:-1]


def test_estimate_of_a_read_log_equals_estimate_of_its_path(log):
    by_path = proxima.estimate(log, tune=False)
    by_log = proxima.estimate(proxima.read_log(log), tune=False)
    np.testing.assert_array_equal(by_log.table.to_numpy(), by_path.table.to_numpy())
    assert without_timings(str(by_log)) == without_timings(str(by_path))


def test_the_summary_and_the_tuning_carry_the_numbers_of_the_report(log):
    result = proxima.estimate(log)
    s = result.summary
    assert s.steps == len(result.table)
    assert s.has_truth and len(s.rms_error) == 3
    rms = [float(v) for v in re.search(r"fx ([0-9.]+) N  fy ([0-9.]+) N  fz ([0-9.]+) N",
                                       str(result)).groups()]
    np.testing.assert_allclose(s.rms_error, rms, atol=5e-5)
    # The RMS against truth, from the table itself.
    error = np.array([result.table[f"f{a}"] - result.table[f"f{a}_true"] for a in "xyz"])
    np.testing.assert_allclose(s.rms_error, np.sqrt(np.mean(error**2, axis=1)), rtol=1e-12)
    t = result.tuning
    assert t.usable and t.status in str(result)
    assert t.force_model == result.estimator_options.force_model
    assert f"{t.levels['position_xy']:.3g}" in str(result)
    # Every force model tried, the chosen one the lowest BIC of those that fit.
    fitting = [f for f in t.fits if f["fitted"] and not f["levels_on_ceiling"]]
    assert min(fitting, key=lambda f: f["bic"])["model"] == t.force_model
    for f in t.fits:
        assert f"{f['model']} {f['bic']:.1f}" in str(result)
    assert s.solve_time["median"] > 0 and s.solve_time["p99"] >= s.solve_time["median"]


def test_tune_returns_the_options_estimate_then_runs_with(log, tmp_path):
    tuned = proxima.tune(log)
    assert tuned.table is None and tuned.summary is None
    config = tmp_path / "tuned.yaml"
    cli = run_cli("estimate", log, "--tune-only", "-o", config)
    assert without_timings(str(tuned)) == without_timings(cli.stdout)[:-1]
    # Estimating with the tuned options and no tuning equals the tuned estimate.
    # (with the rotor drag fitted with them)
    again = proxima.estimate(log, tune=False, estimator_options=tuned.estimator_options,
                             drag=tuned.drag)
    direct = proxima.estimate(log)
    np.testing.assert_array_equal(again.table["fx"], direct.table["fx"])
    # ... and the command line reading the config it wrote (its weights as printed
    # decimals, so to the config's precision).
    out = tmp_path / "reused.csv"
    run_cli("estimate", log, "--config", config, "-q", "-o", out)
    reused = read_csv_columns(out)
    np.testing.assert_allclose(again.table["fx"], reused["fx"], rtol=0, atol=1e-9)
    # Python reading that config is the command line reading it, bit for bit.
    from_config = proxima.estimate(log, config=str(config), tune=False)
    assert_table_equals_cli(from_config.table, out)
    with pytest.raises(ValueError, match="not both"):
        proxima.estimate(log, config=str(config), estimator_options=tuned.estimator_options)


def test_a_given_drag_is_in_the_model_and_its_share_in_the_table(log):
    result = proxima.estimate(log, drag=0.3, tune=False)
    assert result.drag == (0.3, 0.3) and result.drag_origin == "--drag"
    table = result.table
    # An isotropic drag's share is -k v at any attitude, from the estimated velocity.
    for axis in "xyz":
        share = np.array(table[f"f{axis}_drag"])
        np.testing.assert_allclose(share, -0.3 * np.array(table[f"v{axis}"]), atol=1e-12)
    assert np.abs(np.array(table["fx_drag"])).max() > 1e-4  # the log hovers: slow
    with pytest.raises(ValueError, match="drag: 'fast' is not auto, none"):
        proxima.estimate(log, drag="fast")
    with pytest.raises(ValueError, match="drag: '-1' is not"):
        proxima.estimate(log, drag=-1.0)


def test_errors_carry_the_cpp_message(log, tmp_path):
    with pytest.raises(proxima.OptionError) as caught:
        proxima.estimate(log, accelerometer="on")
    assert caught.value.option == "accelerometer"
    cli = run_cli("estimate", log, "--accelerometer", "on", "-o", tmp_path / "e.csv", check=False)
    assert caught.value.rule in cli.stderr
    with pytest.raises(ValueError, match="rate: must be >= 0"):
        proxima.estimate(log, rate=-1)
    with pytest.raises(ValueError, match="unknown force model 'vortex'"):
        proxima.estimate(log, force_model="vortex")
    with pytest.raises(TypeError, match="unknown option 'speed'"):
        proxima.estimate(log, speed=3)
    with pytest.raises(proxima.InputError) as missing:
        proxima.estimate(str(tmp_path / "absent.csv"))
    assert missing.value.file == str(tmp_path / "absent.csv")
    no_mass = tmp_path / "no_mass.csv"
    no_mass.write_text("".join(l for l in open(log) if not l.startswith("# mass_kg")))
    with pytest.raises(proxima.OptionError, match="mass is unknown"):
        proxima.estimate(str(no_mass))


def test_a_px4_ulog_estimates_as_on_the_command_line(tmp_path):
    if not SHARED_ULOG:
        pytest.skip("no shared ULog given (PROXIMA_SHARED_ULOG)")
    out = tmp_path / "ulog.csv"
    cli = run_cli("estimate", SHARED_ULOG, "--mass", "1.5", "--tune", "none", "-q", "-o", out)
    result = proxima.estimate(SHARED_ULOG, mass=1.5, tune=False)
    assert_table_equals_cli(result.table, out)
    assert result.notes  # the ULog conversion and the thrust source
    assert result.summary.accelerometer
    assert without_timings(str(result))[1:] == without_timings(cli.stdout)[1:-1]


def test_two_threads_estimate_as_one(logs):
    serial = [proxima.estimate(p, tune=False) for p in logs[:2]]
    results = [None, None]

    def work(i):
        results[i] = proxima.estimate(logs[i], tune=False)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for one, other in zip(serial, results):
        np.testing.assert_array_equal(one.table.to_numpy(), other.table.to_numpy())
