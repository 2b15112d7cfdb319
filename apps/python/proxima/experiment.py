"""The paper's studies from Python, as ``proxima experiment`` runs them.

    import proxima.experiment
    study = proxima.experiment.ceiling(distances=[0.06, 0.01], seeds=2)
    study.aggregates            # pandas: error, contact, stuck, power per setting
    print(study.summary)        # the markdown summary.md holds

Flight options are proxima.simulate's keywords (the Force-NMPC switches to the estimate at
1 s, as the command line's experiments do).
"""

import proxima
from . import _proxima


class Study:
    """Tables of a study as pandas DataFrames, and its markdown summary."""

    def __init__(self, result, tables):
        import pandas

        for name in tables:
            setattr(self, name, pandas.DataFrame(result[name]))
        self.summary = result["summary"]
        self.seconds = result.get("seconds")

    def __str__(self):
        return self.summary


def ceiling(distances=(0.16, 0.11, 0.06, 0.01, 0.005, 0.003),
            controllers=("pid", "nmpc", "force-nmpc"), seeds=5, first_seed=1, sensitivity=(),
            paper_only=False, threads=0, output_dir=None, **flight):
    """The paper's Section VI: every controller held at every distance, over seeds, with the
    proximity-aware Force-NMPC beside them (the "proximity" variant; paper_only leaves it out).

    Returns a Study: runs (one row per flight, references included), aggregates (per
    variant, controller and distance), summary (markdown). With output_dir, the logs and
    tables are written there as ``proxima experiment ceiling -o`` writes them.
    """
    flight.setdefault("switch_time", 1.0)
    options = proxima.flight_options(**flight)
    result = _proxima._ceiling_experiment(options, list(distances), list(controllers), seeds,
                                          first_seed, list(sensitivity), paper_only, threads,
                                          output_dir or "")
    return Study(result, ("runs", "aggregates"))


def monte_carlo(draws=100, seed=1, controllers=("pid", "force-nmpc"), threads=0,
                output_dir=None, failure_logs=False, **flight):
    """Closed-loop flights under drawn faults (mass and thrust errors, ceiling strength,
    latency, drops, outliers, motor lag, distance).

    Returns a Study: flights (draw, factors, outcome), bins (hold counts per factor bin),
    rates (per controller: holds, touches, stuck, lost_control as fractions), summary.
    With failure_logs, flights has a log column: the Log of each flight that did not hold
    (None for those that did), also written to output_dir/logs.
    """
    flight.setdefault("switch_time", 1.0)
    options = proxima.flight_options(**flight)
    result = _proxima._monte_carlo(options, draws, seed, list(controllers), threads,
                                   output_dir or "", failure_logs)
    return Study(result, ("flights", "bins", "rates"))
