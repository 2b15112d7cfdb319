"""The results of proxima.estimate as plain Python objects.

They hold copies of the C++ results (the table is a Log, moved, not copied), so they pickle:
a Dask worker returns exactly what proxima.estimate returns.
"""

_TUNING_FIELDS = ("status", "usable", "force_model", "levels", "on_bound", "log_likelihood",
                  "initial_log_likelihood", "samples_used", "evaluations", "messages", "notes",
                  "correlation", "options", "specific_force_noise", "drag", "drag_sigma", "fits")
_SUMMARY_FIELDS = ("steps", "rates", "multi_rate", "accelerometer", "thrust_unreliable",
                   "skipped", "resets", "solver_failures", "iteration_limits", "windows",
                   "on_bound", "solve_time", "has_truth", "rms_error")


class _Record:
    """Attributes copied from a C++ result, by name."""

    _fields = ()

    def __init__(self, source=None, **values):
        for name in self._fields:
            setattr(self, name, getattr(source, name) if source is not None else values[name])

    def __repr__(self):
        shown = ", ".join(f"{n}={getattr(self, n)!r}" for n in self._fields[:4])
        return f"{type(self).__name__}({shown}, ...)"


class Tuning(_Record):
    """The noise model fitted to a log by maximum likelihood.

    status ("ok", "poorly_identified", "inconsistent", "failed"), usable, force_model (chosen
    by BIC), levels (standard deviations by name), on_bound (-1 floor, +1 ceiling),
    log_likelihood, initial_log_likelihood (at the preset), samples_used, evaluations,
    messages, notes, correlation (of the log-levels), options (the tuned EstimatorOptions),
    specific_force_noise (the accelerometer's white noise in the log), drag ((horizontal,
    vertical) rotor drag the levels go with [N s/m]), drag_sigma (its 1-sigma, NaN unfitted) and
    fits (every force model tried: model, fitted, bic, levels_on_ceiling, consistent; the chosen
    one has the lowest BIC of those with no level on its ceiling).
    """

    _fields = _TUNING_FIELDS


class EstimateSummary(_Record):
    """Statistics of an estimate's run.

    steps, rates (samples, position, velocity, specific_force [Hz]), multi_rate,
    accelerometer, thrust_unreliable, skipped (one line per kind of sample left out),
    resets, solver_failures and iteration_limits (per window when smoothing), windows
    (smoothing windows solved, 0 when filtering), on_bound, solve_time (median, p99, max [s]),
    has_truth, rms_error ((fx, fy, fz) [N] against f*_true, None without truth).
    """

    _fields = _SUMMARY_FIELDS


class Estimate:
    """What proxima.estimate did.

    table: the estimate as a Log (the columns of ``proxima estimate -o``; None after tune),
    tuning (Tuning or None), summary (EstimateSummary or None), estimator_options (what ran),
    preset_options (what the tuning started from), guard (why a tuned model was not used, one
    line each), drag ((horizontal, vertical) rotor drag in the model [N s/m]) and drag_origin
    ("the tuning", "--drag", a vehicle file, or "" for none), path, mass, mass_origin, notes, rows,
    wall_time [s]. str() is the report ``proxima estimate`` prints; brief_report() one line.
    """

    def __init__(self, job):
        self.table = job.table
        self.tuning = Tuning(job.tuning) if job.tuning is not None else None
        self.summary = EstimateSummary(job.summary) if job.summary is not None else None
        self.estimator_options = job.estimator_options
        self.preset_options = job.preset_options
        self.guard = job.guard
        self.drag = job.drag
        self.drag_origin = job.drag_origin
        self.path = job.path
        self.mass = job.mass
        self.mass_origin = job.mass_origin
        self.notes = job.notes
        self.rows = job.rows
        self.wall_time = job.wall_time
        self._full_report = job.full_report()
        self._brief_report = job.brief_report()

    def full_report(self):
        """The report of ``proxima estimate`` (without its output line)."""
        return self._full_report

    def brief_report(self):
        """One line: log, model, tuning status, steps, failures, RMS error, time."""
        return self._brief_report

    def __str__(self):
        return self._full_report

    def __repr__(self):
        return f"<proxima.Estimate {self._brief_report}>"


class EstimateFailure:
    """A log whose estimate failed: its path and the error (summary_table lists it)."""

    def __init__(self, path, error):
        self.path = path
        self.error = error

    def __str__(self):
        return f"{self.path}: {type(self.error).__name__}: {self.error}"

    __repr__ = __str__


class Flight:
    """A simulated flight: log (a Log: the v1 columns with the truth, f*_true, and the
    estimate), summary (errors, contact, tilt, power, solver times), str() the report of
    ``proxima simulate``."""

    def __init__(self, result):
        self.log = result["log"]
        self.summary = result["summary"]
        self._report = result["report"]

    def __str__(self):
        return self._report

    def __repr__(self):
        s = self.summary
        return (f"<proxima.Flight {len(self.log)} rows, position error "
                f"{s['mean_position_error']:.4f} m, contact {s['contact_time']:.2f} s>")


class Calibration:
    """What proxima.calibrate fitted: status, message, usable, values and sigmas (by
    parameter name), fitted (names), correlation (of the fitted, in that order),
    reduced_chi_square, rms_position_error, rms_velocity_error, at_bounds, notes, vehicle
    (the calibrated values), str() the report of ``proxima calibrate``."""

    def __init__(self, result):
        self._report = result.pop("report")
        self.__dict__.update(result)

    def __str__(self):
        return self._report

    def __repr__(self):
        return f"<proxima.Calibration {self.status}: {self.values}>"
