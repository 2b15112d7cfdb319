"""proxima.calibrate against `proxima calibrate` on the same throttle logs: the same report
and the same vehicle file."""

import re

import pytest

import proxima
from conftest import run_cli


@pytest.fixture(scope="module")
def throttle_logs(tmp_path_factory):
    """Throttle-only flights of a vehicle whose throttle map is known (T_max 32 N, f 0.38)."""
    folder = tmp_path_factory.mktemp("throttle")
    vehicle = folder / "true_vehicle.yaml"
    vehicle.write_text("mass: 1.4\nthrottle_max_thrust: 32\nthrottle_curve: 0.38\n")
    paths = []
    for i in (1, 2, 3):
        path = folder / f"throttle{i}.csv"
        run_cli("simulate", "--vehicle", vehicle, "--log-throttle", "--ceiling-model", "none",
                "--no-ground-effect", "--ceiling-height", 4, "--start-distance", 1.0 + 0.5 * i,
                "-d", 0.5, "--hover-time", 1, "--climb-time", 1.0 + 0.5 * i, "-T", 6, "--seed", i,
                "-o", path)
        paths.append(str(path))
    return paths


def without_seconds(text):
    return [re.sub(r", [0-9.]+ s$", ", _ s", l) for l in text.splitlines()]


def test_calibrate_equals_the_command_line(throttle_logs, tmp_path):
    cli_vehicle, py_vehicle = tmp_path / "cli.yaml", tmp_path / "py.yaml"
    cli = run_cli("calibrate", *throttle_logs, "-o", cli_vehicle)
    result = proxima.calibrate(throttle_logs, output=str(py_vehicle))
    printed = without_seconds(cli.stdout)
    assert printed[-1].startswith("  vehicle file ")
    assert without_seconds(str(result)) == printed[:-1]
    assert py_vehicle.read_text() == cli_vehicle.read_text()
    assert result.status == "converged" and result.usable
    assert result.fitted == ["max_thrust", "thrust_curve"]
    assert result.values["max_thrust"] == pytest.approx(32.0, rel=0.01)
    assert result.correlation.shape == (2, 2)
    assert result.vehicle["throttle_max_thrust"] == result.values["max_thrust"]


def test_what_the_data_cannot_give_is_a_status(throttle_logs, tmp_path):
    out = tmp_path / "never.yaml"
    result = proxima.calibrate(throttle_logs[0], fit=["mass", "max_thrust"], output=str(out))
    assert result.status == "not identifiable" and not result.usable
    assert "cannot separate mass and max_thrust" in str(result)
    assert not out.exists()
    with pytest.raises(proxima.OptionError, match="one payload per log") as caught:
        proxima.calibrate(throttle_logs[:2], payloads=[0.2])
    assert caught.value.option == "payloads"
    with pytest.raises(ValueError, match="unknown calibration parameter 'gravity'"):
        proxima.calibrate(throttle_logs[0], fixed={"gravity": 9.0})
    with pytest.raises(ValueError, match="impossible bounds"):
        proxima.calibrate(throttle_logs[0], bounds={"max_thrust": (40, 20)})
