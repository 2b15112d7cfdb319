"""proxima: force estimation and NMPC for multirotors close to surfaces.

The C++ library from Python: read a flight log (v1 CSV or PX4 ULog), estimate the external
force over it as ``proxima estimate`` does (the same options, the same report, the same
numbers), and run the moving-horizon estimator, the EKF and the NMPC step by step.

    import proxima
    log = proxima.read_log("flight.ulg")
    result = proxima.estimate(log, mass=1.5)
    print(result)                      # the report of `proxima estimate`
    frame = result.table.to_pandas()   # t, fx, fy, fz, sigma_fx, ...

C++ work runs without the GIL, so threads estimate logs in parallel;
``proxima.dask.estimate_many`` spreads logs over a Dask cluster.
"""

from ._proxima import (  # noqa: F401
    CeilingKnowledge,
    EkfForceObserver,
    EstimateOptions,
    EstimatorOptions,
    EstimatorUpdate,
    FlightOptions,
    InputError,
    Log,
    MovingHorizonEstimator,
    NmpcOptions,
    NmpcStep,
    NonlinearMpc,
    OptionError,
    QpOptions,
    ceiling_thrust_gain,
    estimator_presets,
    read_log,
)
from . import _proxima
from ._options import apply_keywords as _apply_keywords
from ._results import Calibration, Estimate, EstimateFailure, EstimateSummary, Flight, Tuning

__all__ = [
    "Calibration", "CeilingKnowledge", "EkfForceObserver", "Estimate", "EstimateFailure",
    "EstimateOptions", "EstimateSummary", "EstimatorOptions", "EstimatorUpdate", "Flight",
    "FlightOptions", "InputError", "Log", "MovingHorizonEstimator", "NmpcOptions", "NmpcStep",
    "NonlinearMpc", "OptionError", "QpOptions", "Tuning", "calibrate", "ceiling_thrust_gain",
    "estimate", "estimate_options", "estimator_options", "estimator_presets", "flight_options",
    "nmpc_options", "read_log", "simulate", "summary_table", "tune",
]


def estimate_options(**options):
    """EstimateOptions from keywords (see estimate); TypeError for an unknown name."""
    return _apply_keywords(EstimateOptions(), options, "estimate")


def estimate(log, **options):
    """Estimates the external force over a log, as ``proxima estimate`` does.

    `log` is a path (v1 CSV or PX4 ULog) or a Log from read_log. Options (the CLI's, by the
    same names): mass [kg] (else the vehicle's, else the log's ``# mass_kg``), vehicle (a
    vehicle YAML, e.g. from calibrate), config (a config file whose ``estimator:`` section
    applies to the preset, e.g. from ``proxima estimate --tune-only``; its weights are then
    kept: tune defaults to False), drag ("auto", "none", K or (KH, KV) [N s/m]),
    preset ("default", "fast", "paper", "paper-inverse"), estimator ("mhe", "ekf"),
    mode ("filter", "smooth"), rate [Hz] (0, the default: every sample), interval_input
    ("mean" of each interval's two samples, "held" as on the vehicle), iterations, tune (True: fit
    the noise model to the log first), force_model ("auto", "random-walk", "force-rate",
    "gauss-markov"), accelerometer ("auto", "on", "off"), max_position, max_velocity,
    max_thrust, max_angle, max_specific_force, estimator_options (an EstimatorOptions that
    replaces the preset), parallel_tuning (fit the force models in threads; False where
    logs already run in parallel). Returns an Estimate: .table (a Log), .tuning, .summary, and
    str() the CLI's report. Raises InputError for a bad log, OptionError or ValueError
    for options the log cannot meet.
    """
    if options.get("config"):
        options.setdefault("tune", False)
    return Estimate(_proxima._estimate(log, estimate_options(**options)))


def tune(log, **options):
    """Fits the estimator's noise model to a log (estimate's options), without estimating.

    Returns an Estimate whose .tuning holds the levels and whose .estimator_options are
    the tuned options (pass them to MovingHorizonEstimator or to estimate).
    """
    options.setdefault("tune", True)
    return Estimate(_proxima._estimate(log, estimate_options(tune_only=True, **options)))


def estimator_options(preset="default", mass=1.4, **fields):
    """EstimatorOptions of a preset for `mass` [kg], with fields set by keyword."""
    return _apply_keywords(EstimatorOptions(preset, mass), fields, "EstimatorOptions")


def nmpc_options(paper=False, **fields):
    """NmpcOptions (the defaults, or the paper's Table II), with fields set by keyword."""
    return _apply_keywords(NmpcOptions.paper() if paper else NmpcOptions(), fields, "NmpcOptions")


def summary_table(results):
    """One pandas DataFrame row per result (Estimate, or EstimateFailure for a failed log).

    Columns: log, rows, steps, rate_hz, position_hz, tuning, force_model, solver_failures,
    resets, on_bound, rms_fx, rms_fy, rms_fz (NaN without truth), time_s, error (a failed
    log's exception and message).
    """
    import pandas

    rows = []
    for result in results:
        if isinstance(result, EstimateFailure):
            rows.append({"log": result.path, "error": f"{type(result.error).__name__}: "
                                                     f"{result.error}"})
            continue
        row = {
            "log": result.path,
            "rows": result.rows,
            "tuning": result.tuning.status if result.tuning is not None else "none",
            "force_model": result.estimator_options.force_model,
            "time_s": result.wall_time,
            "error": "",
        }
        summary = result.summary
        if summary is not None:
            rms = summary.rms_error or (float("nan"),) * 3
            row.update(
                steps=summary.steps,
                rate_hz=summary.rates["samples"],
                position_hz=summary.rates["position"],
                solver_failures=summary.solver_failures,
                resets=summary.resets,
                on_bound=summary.on_bound,
                rms_fx=rms[0],
                rms_fy=rms[1],
                rms_fz=rms[2],
            )
        rows.append(row)
    columns = ["log", "rows", "steps", "rate_hz", "position_hz", "tuning", "force_model",
               "solver_failures", "resets", "on_bound", "rms_fx", "rms_fy", "rms_fz", "time_s",
               "error"]
    return pandas.DataFrame(rows, columns=columns)


def flight_options(**options):
    """FlightOptions from keywords (see simulate); TypeError for an unknown name."""
    return _apply_keywords(FlightOptions(), options, "simulate")


def simulate(**options):
    """One closed-loop flight under a ceiling, as ``proxima simulate`` flies it.

    Options (the CLI's, by the same names): controller ("pid", "nmpc", "force-nmpc"),
    estimator ("default", "none", "mhe", "ekf"), ceiling_distance [m], seed, duration,
    switch_time, start_distance, hover_time, climb_time, settle_time [s], ceiling_model
    ("momentum", "stress", "none"), alpha, ceiling_height, ground_effect, vehicle (YAML),
    mass, mocap_rate, mocap_noise, mocap_latency, mocap_drop, mocap_outliers, plant_rate,
    controller_rate, nominal_input, sqp_iterations, nmpc_clearance [m], nmpc_force
    ("constant", "proximity"), nmpc_alpha, delay_compensation, estimator_options,
    force_step (3 values [N]) with force_step_time, force_sine with force_sine_frequency,
    log_throttle. Returns a Flight: .log, .summary, str() the report.
    """
    return Flight(_proxima._simulate(flight_options(**options)))


def calibrate(logs, fit=("max_thrust", "thrust_curve"), mass=None, vehicle="", fixed=None,
              priors=None, bounds=None, payloads=(), objective="output-error",
              algorithm="slsqp", global_start=False, hover_shortcut=False, output=""):
    """Fits mass and thrust parameters to logged flights, as ``proxima calibrate`` does.

    `logs`: paths (v1 CSV or PX4 ULog, with throttle). fit: parameter names (mass,
    max_thrust, thrust_curve, drag_horizontal, drag_vertical, ceiling_alpha); fixed
    {name: value}; priors {name: (mean, sigma)}; bounds {name: (low, high)}; payloads: one per
    log [kg]; objective "output-error", "equation-error" or "prediction-error"; algorithm "slsqp",
    "lbfgs" or "bobyqa". With output, a usable fit is written there as a vehicle YAML.
    Returns a Calibration (a failed fit is its status, not an exception).
    """
    import os

    paths = [os.fspath(logs)] if isinstance(logs, (str, os.PathLike)) else [os.fspath(p) for p in logs]
    return Calibration(_proxima._calibrate(paths, list(fit), mass, vehicle, fixed or {},
                                           priors or {}, bounds or {}, list(payloads), objective,
                                           algorithm, global_start, hover_shortcut, output))
