#include "proxima/offline/log_estimation.h"

#include "proxima/models/name_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "log_samples.h"
#include "proxima/estimation/moving_horizon_estimator.h"
#include "proxima/models/rotation.h"
#include "proxima/models/statistics.h"

namespace proxima {
namespace {

const char* const kTruthColumns[] = {"fx_true", "fy_true", "fz_true"};

int StatusCode(EstimatorStatus status) { return static_cast<int>(status); }

// The estimate's columns, a row per emitted sample. With a rotor drag in
// the model, fx, fy, fz (and fbx, fby, fbz) are the whole external force,
// the state's force plus the drag's share, which fx_drag, ... hold.
class OutputTable {
 public:
  OutputTable(const FlightLog& input, bool has_truth, bool accelerometer, const RotorDrag& drag)
      : has_truth_(has_truth), accelerometer_(accelerometer), drag_(drag) {
    // A table, several names a line.
    // clang-format off
    for (const char* c : {"t", "fx", "fy", "fz", "sigma_fx", "sigma_fy", "sigma_fz", "status",
                          "on_bound", "x", "y", "z", "vx", "vy", "vz", "thrust",
                          "thrust_reliable", "fbx", "fby", "fbz"}) {
      // clang-format on
      log_.AddColumn(c);
    }
    if (accelerometer) {
      for (const char* c : {"bx", "by", "bz"}) log_.AddColumn(c);
    }
    if (input.HasColumn("airborne")) {
      airborne_ = &input.Column("airborne");
      log_.AddColumn("airborne");
    }
    if (has_truth) {
      for (const char* c : kTruthColumns) log_.AddColumn(c);
    }
    if (!drag.IsZero()) {
      for (const char* c : {"fx_drag", "fy_drag", "fz_drag"}) log_.AddColumn(c);
    }
    for (const auto& [key, value] : input.metadata()) log_.SetMetadata(key, value);
  }
  // x: the state; u: the inputs used (estimated); row: the log's row.
  void Add(double t, const Eigen::VectorXd& x, const Eigen::Vector4d& u,
           const Eigen::MatrixXd& covariance, EstimatorStatus status, bool on_bound,
           const FlightSample& sample, std::size_t row, const double* truth) {
    const Eigen::Quaterniond attitude =
        QuaternionFromEulerZyx(u[input::kRoll], u[input::kPitch], u[input::kYaw]);
    const Eigen::Vector3d body_z = attitude * Eigen::Vector3d::UnitZ();
    Eigen::Vector3d drag;
    RotorDragForce(body_z.data(), x.data() + state::kVelocity, drag_.horizontal, drag_.vertical,
                   drag.data());
    const Eigen::Vector3d force = x.segment<3>(state::kForce) + drag;
    std::vector<double> out = {t, force.x(), force.y(), force.z()};
    for (int i = 0; i < 3; ++i) {
      out.push_back(covariance.size() ? std::sqrt(std::max(0.0, covariance(6 + i, 6 + i)))
                                      : std::nan(""));
    }
    out.push_back(StatusCode(status));
    out.push_back(on_bound ? 1.0 : 0.0);
    for (int i = 0; i < 6; ++i) out.push_back(x[i]);
    out.push_back(u[input::kThrust]);
    out.push_back(sample.thrust_reliable ? 1.0 : 0.0);
    const Eigen::Vector3d body = attitude.conjugate() * force;
    out.insert(out.end(), body.data(), body.data() + 3);
    if (accelerometer_) {
      for (int i = 0; i < 3; ++i) out.push_back(x[AccelerometerModel::kBias + i]);
    }
    if (airborne_) out.push_back((*airborne_)[row]);
    if (has_truth_) out.insert(out.end(), truth, truth + 3);
    if (!drag_.IsZero()) out.insert(out.end(), drag.data(), drag.data() + 3);
    log_.AppendRow(out);
  }
  FlightLog& log() { return log_; }

 private:
  bool has_truth_;
  bool accelerometer_;
  RotorDrag drag_;
  const std::vector<double>* airborne_ = nullptr;
  FlightLog log_;
};

}  // namespace

namespace {

const NameTable<EstimationMode> kModeNames = {{"filter", EstimationMode::kFilter},
                                              {"smooth", EstimationMode::kSmooth}};
const NameTable<IntervalInput> kIntervalInputNames = {{"mean", IntervalInput::kMean},
                                                      {"held", IntervalInput::kHeld}};

}  // namespace

IntervalInput ParseIntervalInput(const std::string& name) {
  return ParseName(name, kIntervalInputNames, "interval input");
}

std::string IntervalInputName(IntervalInput input) { return NameOf(input, kIntervalInputNames); }

EstimationMode ParseEstimationMode(const std::string& name) {
  return ParseName(name, kModeNames, "mode");
}

std::string EstimationModeName(EstimationMode mode) { return NameOf(mode, kModeNames); }

std::vector<std::string> EstimationModeNames() { return NamesOf(kModeNames); }

bool LogEstimationOptions::IsValid(std::string* error) const {
  if (!(mass > 0.0) || !std::isfinite(mass)) {
    *error =
        "the vehicle mass is missing or not positive (a PreparedLog's mass, from "
        "the vehicle, an override or the log's # mass_kg line)";
    return false;
  }
  if (!(rate >= 0.0)) {
    *error = "estimator rate must be >= 0 Hz";
    return false;
  }
  if (mode == EstimationMode::kSmooth && estimator != EstimatorKind::kMhe) {
    *error = "smoothing needs the MHE (--estimator mhe)";
    return false;
  }
  if (!limits.IsValid(error)) return false;
  if (smoothing_window < 8) {
    *error = "smoothing window must be >= 8 nodes";
    return false;
  }
  return estimator_options.IsValid(error);
}

bool LogHasSpecificForce(const FlightLog& log) {
  return log.HasColumn("ax") && log.HasColumn("ay") && log.HasColumn("az");
}

LogEstimationResult EstimateLog(const FlightLog& log, const LogEstimationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (options.estimator_options.model.accelerometer && !LogHasSpecificForce(log)) {
    throw std::invalid_argument(
        "the accelerometer model needs the log's ax, ay, az columns (body specific force)");
  }
  const internal::LogSamples samples(
      log, options.rate, options.limits, options.mass,
      options.estimator_options.model.accelerometer ? IntervalInput::kHeld : options.interval_input,
      options.estimator_options.max_gap);
  const std::vector<double>& t = log.Column("t");
  bool has_truth = true;
  for (const char* c : kTruthColumns) has_truth = has_truth && log.HasColumn(c);
  std::vector<const std::vector<double>*> true_force;
  if (has_truth) {
    for (const char* c : kTruthColumns) true_force.push_back(&log.Column(c));
  }

  const std::vector<size_t>& rows = samples.rows();
  auto truth = [&](size_t r, double* out) {
    for (int i = 0; i < 3; ++i) out[i] = has_truth ? (*true_force[i])[r] : 0.0;
  };
  const Eigen::VectorXd parameters = EstimatorParameters(options.mass, options.drag);

  LogEstimationResult result;
  LogEstimationSummary& s = result.summary;
  OutputTable table(log, has_truth, options.estimator_options.model.accelerometer, options.drag);
  std::vector<double> solve_times;
  EstimatorOptions estimator_options = options.estimator_options;
  auto report = [&](size_t done) {
    if (options.progress && (done % 200 == 0 || done == rows.size())) {
      options.progress(static_cast<double>(done) / rows.size());
    }
  };
  SkippedSamples non_finite{
      "a measurement entry not finite once weighted (it would overflow)", "entry left out", {}};
  auto count = [&](const EstimatorSummary& e) {
    s.resets += e.status == EstimatorStatus::kReset;
    s.solver_failures += e.status == EstimatorStatus::kSolverFailure;
    s.iteration_limits += e.status == EstimatorStatus::kIterationLimit;
    s.on_bound += e.on_bound;
    solve_times.push_back(e.solve_time);
  };

  // Runs a causal estimator over the samples, handing on every update.
  auto run_filter = [&](EstimatorKind kind, const auto& use) {
    const std::unique_ptr<ForceEstimator> estimator =
        MakeForceEstimator(kind, estimator_options, options.mass, options.drag);
    for (size_t i = 0; i < rows.size(); ++i) {
      const FlightSample sample = samples.At(rows[i]);
      use(i, sample, estimator->Update(t[rows[i]], sample));
    }
  };

  if (options.mode == EstimationMode::kFilter) {
    run_filter(options.estimator, [&](size_t i, const FlightSample& sample,
                                      const EstimatorSummary& e) {
      const size_t r = rows[i];
      count(e);
      if (e.skipped_entries) non_finite.rows.push_back(r + 1);
      double f[3];
      truth(r, f);
      table.Add(t[r], e.state, e.input.head<4>(), e.covariance, e.status, e.on_bound, sample, r, f);
      report(i + 1);
    });
  } else {
    // Windows of W nodes solved every W/2 samples; each emits the samples
    // in its middle half (the first window from its start, the last to the
    // end). Every node starts from the EKF's estimate with the same noise
    // model (a few microseconds a sample): the Gauss-Newton then descends
    // from a trajectory near the optimum, where the model's prediction over
    // W/2 unsolved samples drifts far on an aggressive flight, and a window
    // started there can end at the iteration limit between the bounds.
    std::vector<Eigen::VectorXd> starts;
    run_filter(EstimatorKind::kEkf, [&](size_t, const FlightSample&, const EstimatorSummary& e) {
      starts.push_back(e.state);
    });
    const int window = options.smoothing_window;
    const int stride = window / 2;
    estimator_options.window = window;
    estimator_options.max_iterations = std::max(estimator_options.max_iterations, 20);
    estimator_options.compute_covariance = false;
    VisitForceModel(estimator_options, [&](auto model) {
      using Estimator = BasicMovingHorizonEstimator<decltype(model)>;
      Estimator mhe(estimator_options, parameters, model);
      typename Estimator::Measurement y;
      typename Estimator::MeasurementMask mask;
      const typename Estimator::Measurement sqrt_weight =
          estimator_options.measurement_weight.cwiseSqrt();
      size_t emitted = 0;  // rows[emitted] is the next sample to write
      size_t since_solve = 0;
      for (size_t i = 0; i < rows.size(); ++i) {
        const size_t r = rows[i];
        ToEstimatorMeasurement<Estimator>(samples.At(r), &y, &mask);
        // What the estimator would leave out, counted here (Push has no summary).
        if (MaskNonFiniteEntries(sqrt_weight, y, &mask)) non_finite.rows.push_back(r + 1);
        mhe.Push(t[r], y, mask, starts[i]);
        ++since_solve;
        const bool last = i + 1 == rows.size();
        const bool segment_ends =
            last || t[rows[i + 1]] - t[r] > estimator_options.max_gap || !(t[rows[i + 1]] > t[r]);
        const bool full = mhe.window_size() == window;
        if ((full && since_solve >= static_cast<size_t>(stride)) || segment_ends) {
          const EstimatorSummary e = mhe.Solve();
          count(e);
          ++s.windows;
          since_solve = 0;
          // Emit up to the window's three-quarter point, or all of it where
          // the segment ends. Node k of the window holds rows[first + k].
          const size_t end = segment_ends ? i + 1 : i + 1 - window / 4;
          const size_t first = i + 1 - mhe.window_size();
          for (; emitted < end; ++emitted) {
            const int k = static_cast<int>(emitted - first);
            double f[3];
            truth(rows[emitted], f);
            const Eigen::VectorXd x = mhe.NodeState(k);
            const bool on_bound = (x.array() <= estimator_options.state_lower.array()).any() ||
                                  (x.array() >= estimator_options.state_upper.array()).any();
            table.Add(t[rows[emitted]], x, mhe.NodeInput(k), Eigen::MatrixXd(), e.status, on_bound,
                      samples.At(rows[emitted]), rows[emitted], f);
          }
        }
        report(i + 1);
      }
    });
  }

  result.estimate = std::move(table.log());
  s.steps = static_cast<int>(rows.size());
  s.rates = samples.rates();
  s.multi_rate = samples.multi_rate();
  s.accelerometer = options.estimator_options.model.accelerometer;
  for (size_t r : rows) s.thrust_unreliable += !samples.At(r).thrust_reliable;
  s.skipped = samples.skipped();
  if (!non_finite.rows.empty()) s.skipped.push_back(std::move(non_finite));
  s.solve_time = ComputePercentiles(std::move(solve_times));
  s.has_truth = has_truth;
  if (has_truth) {
    const FlightLog& out = result.estimate;
    const char* names[] = {"fx", "fy", "fz"};
    for (int a = 0; a < 3; ++a) {
      const auto& e = out.Column(names[a]);
      const auto& f = out.Column(kTruthColumns[a]);
      double sum = 0.0;
      for (size_t k = 0; k < e.size(); ++k) sum += (e[k] - f[k]) * (e[k] - f[k]);
      s.rms_error[a] = e.empty() ? 0.0 : std::sqrt(sum / e.size());
    }
  }
  return result;
}

}  // namespace proxima
