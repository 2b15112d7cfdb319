#ifndef PROXIMA_ESTIMATION_SRC_AXIS_KALMAN_LIKELIHOOD_H_
#define PROXIMA_ESTIMATION_SRC_AXIS_KALMAN_LIKELIHOOD_H_

#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "proxima/estimation/axis_kalman_update.h"
#include "proxima/estimation/noise_levels.h"
#include "proxima/estimation/noise_tuning.h"
#include "proxima/models/constants.h"
#include "proxima/models/integrators.h"
#include "proxima/models/rotor_drag.h"
#include "proxima/models/translational_model.h"
#include "tuning_samples.h"

namespace proxima::internal {

/// The tuner's likelihood: a Kalman filter per axis on [p_i, v_i, F_i]
/// (and dF_i for the force-rate model, NA = 4) with the estimators' own
/// discretisation of the model (its integrator, at every interval length
/// of the log), the process noise of the estimators per interval
/// (variance x h / dt) plus the thrust and attitude noise through the
/// acceleration, and [p_i, v_i] measured where the sample has them. The
/// rotor drag is a known acceleration from the velocity at the interval's
/// start (measured, else the filter's between a multi-rate log's fixes) and
/// the attitude (the axes' coupling through a tilted body exact in the
/// mean, neglected in the covariance), so a drag costs no new
/// discretisation. With the accelerometer (NB = 1: options.accelerometer),
/// a sample's specific force measures each axis' force plus a bias state
/// (a random walk at the accelerometer's levels), less the drag, as the
/// accelerometer's estimator measures it.
template <int NA, int NB = 0>
class AxisKalmanLikelihood {
  static constexpr int N = NA + NB;  // per axis: the model's states, then the bias

 public:
  using Run = TuningSamples::Run;

  AxisKalmanLikelihood(const TuningSamples& samples, const NoiseTuningOptions& options)
      : samples_(samples), options_(options) {
    const auto& s = samples.samples();
    interval_.assign(s.size(), -1);
    std::unordered_map<long, int> index;
    for (size_t k = 1; k < s.size(); ++k) {
      // Lengths to the microsecond share one discretisation.
      const long key = std::lround((s[k].time - s[k - 1].time) * 1e6);
      const auto [it, added] = index.emplace(key, static_cast<int>(lengths_.size()));
      if (added) lengths_.push_back(key * 1e-6);
      interval_[k] = it->second;
    }
    transitions_.resize(lengths_.size());
  }

  /// Discretises `model` over every interval length of the log: per axis,
  /// the state transition and the response to a unit acceleration (the
  /// thrust's column over m). False if the model fails.
  template <class Model>
  bool SetModel(const Model& model) {
    static_assert(Model::kNumStates == 3 * NA, "one axis of the model per NA states");
    const DiscreteDynamics<Model> dynamics(
        options_.integrator, IntegratorOptions::WithSteps(options_.integrator_steps), model);
    const auto p = MakeModelParameters(options_.mass);  // the drag is an input here
    double x[Model::kNumStates] = {}, next[Model::kNumStates];
    const double u[4] = {options_.mass * kGravity, 0.0, 0.0, 0.0};
    typename DiscreteDynamics<Model>::Jacobians d;
    for (size_t j = 0; j < lengths_.size(); ++j) {
      if (!dynamics.LinearizeStateInput(x, u, p.data(), lengths_[j], next, &d)) return false;
      // Axis z (index 2 of each block of three); the axes are alike.
      for (int a = 0; a < NA; ++a) {
        for (int b = 0; b < NA; ++b) transitions_[j].phi(a, b) = d.state(3 * a + 2, 3 * b + 2);
        transitions_[j].response[a] = options_.mass * d.input(3 * a + 2, 0);
      }
    }
    return true;
  }

  /// Log-likelihood of the innovations of `runs` under the levels and the
  /// rotor drag. With `check`, also fills the innovation statistics of
  /// those runs.
  double LogLikelihood(const NoiseLevels& levels, const RotorDrag& drag,
                       const std::vector<Run>& runs, NoiseTuningResult* check = nullptr) const {
    using L = NoiseLevels;
    using Vector = Eigen::Matrix<double, N, 1>;
    using Matrix = Eigen::Matrix<double, N, N>;
    const auto& samples = samples_.samples();
    auto square = [](double v) { return v * v; };
    const double thrust_variance = square(levels[L::kThrust]);
    const double attitude_variance = square(levels[L::kAttitude]);
    // A diffuse start for the force (and its rate, per second).
    const double force_variance = square(options_.mass * kGravity);
    const double drag_h = drag.horizontal / options_.mass, drag_v = drag.vertical / options_.mass;
    const AccelerometerNoise noise = options_.accelerometer.value_or(AccelerometerNoise{});
    const double specific_force_variance = NB ? square(noise.specific_force) : 0.0;
    const double mass_squared = square(options_.mass);
    // The accelerometer measures F + m b [N].
    Vector force_row = Vector::Zero();
    force_row[2] = 1.0;
    if constexpr (NB == 1) force_row[NA] = options_.mass;
    Axis axes[2];
    for (int z = 0; z < 2; ++z) {
      axes[z].position = square(levels[z ? L::kPositionZ : L::kPositionXy]);
      axes[z].velocity = square(levels[z ? L::kVelocityZ : L::kVelocityXy]);
      axes[z].process[0] = square(levels[L::kPositionProcess]);
      axes[z].process[1] = square(levels[z ? L::kVelocityProcessZ : L::kVelocityProcessXy]);
      axes[z].process[2] = square(levels[z ? L::kForceProcessZ : L::kForceProcessXy]);
      if constexpr (NA == 4) {
        axes[z].process[3] = square(levels[z ? L::kForceRateProcessZ : L::kForceRateProcessXy]);
      }
      if constexpr (NB == 1) axes[z].process[NA] = square(noise.bias_walk) * options_.dt;
    }

    std::array<ChannelSums, 6> channels;
    long outliers = 0, checked = 0;
    double log_likelihood = 0.0;
    for (const Run& run : runs) {
      // From the run's first sample with both position and velocity.
      int begin = run.begin;
      while (begin < run.end && !(samples[begin].has_position && samples[begin].has_velocity)) {
        ++begin;
      }
      if (begin == run.end) continue;
      Vector x[3];
      Matrix p[3];
      for (int i = 0; i < 3; ++i) {
        const Axis& axis = axes[i == 2];
        x[i].setZero();
        x[i][0] = samples[begin].position[i];
        x[i][1] = samples[begin].velocity[i];
        p[i].setZero();
        p[i].diagonal().setConstant(force_variance);
        p[i](0, 0) = axis.position;
        p[i](1, 1) = axis.velocity;
        if constexpr (NB == 1) p[i](NA, NA) = square(noise.initial_bias);
      }
      for (auto& c : channels) c.has_previous = false;
      for (int k = begin; k < run.end; ++k) {
        const TuningSamples::Sample& s = samples[k];
        const bool counted = k >= run.first_counted;
        const bool joint = s.has_position && s.has_velocity;
        double sample_nis = 0.0;
        // The joint updates' det S over the axes, one logarithm per sample
        // (det S >= r0 r1, above 1e-17 on the levels' search box: three
        // such products are far from underflow).
        double det_product = 1.0;
        const bool accelerometer = NB == 1 && s.has_specific_force;
        double sample_drag[3] = {0.0, 0.0, 0.0};  // at k, per mass, for the accelerometer
        if (accelerometer && (drag_h != 0.0 || drag_v != 0.0)) {
          const double filtered[3] = {x[0][1], x[1][1], x[2][1]};
          RotorDragForce(s.body_z.data(), s.has_velocity ? s.velocity.data() : filtered, drag_h,
                         drag_v, sample_drag);
        }
        double drag_acceleration[3] = {0.0, 0.0, 0.0};  // over the interval to k
        if (k > begin && (drag_h != 0.0 || drag_v != 0.0)) {
          const TuningSamples::Sample& start = samples[k - 1];
          const double filtered[3] = {x[0][1], x[1][1], x[2][1]};
          RotorDragForce(start.body_z.data(), start.has_velocity ? start.velocity.data() : filtered,
                         drag_h, drag_v, drag_acceleration);
        }
        for (int i = 0; i < 3; ++i) {
          const Axis& axis = axes[i == 2];
          if (k > begin) {
            const TuningSamples::Sample& previous = samples[k - 1];
            const Transition& t = transitions_[interval_[k]];
            const double ratio = (s.time - previous.time) / options_.dt;
            const double input_variance = previous.thrust_gain[i] * thrust_variance +
                                          previous.attitude_gain[i] * attitude_variance;
            x[i] = t.phi * x[i] + t.response * (previous.acceleration[i] + drag_acceleration[i]);
            p[i] = t.phi * p[i] * t.phi.transpose() +
                   input_variance * t.response * t.response.transpose();
            p[i].diagonal() += ratio * axis.process;
          }
          if (accelerometer) {
            // F + m b, which the specific force measures: m (R a - thrust
            // R e3 / m) less the drag.
            const double measured = options_.mass * (s.specific_force[i] - sample_drag[i]);
            const double variance = mass_squared * specific_force_variance +
                                    s.body_z[i] * s.body_z[i] * thrust_variance;
            if (!ScalarUpdate(force_row, measured, variance, counted, &x[i], &p[i], &log_likelihood,
                              nullptr)) {
              return -std::numeric_limits<double>::infinity();
            }
          }
          if (!joint) {
            if (s.has_position || s.has_velocity) {
              const int m = s.has_position ? 0 : 1;
              const double measured = m == 0 ? s.position[i] : s.velocity[i];
              if (!ScalarUpdate(Vector::Unit(m), measured, m == 0 ? axis.position : axis.velocity,
                                counted, &x[i], &p[i], &log_likelihood,
                                check ? &channels[3 * m + i] : nullptr)) {
                return -std::numeric_limits<double>::infinity();
              }
            }
            continue;
          }
          // Joint update with [p_i, v_i].
          const double e0 = s.position[i] - x[i][0], e1 = s.velocity[i] - x[i][1];
          PositionVelocityUpdate<N> update;
          if (!UpdateWithPositionAndVelocity(axis.position, axis.velocity, &p[i], &update)) {
            return -std::numeric_limits<double>::infinity();
          }
          if (counted) {
            det_product *= update.det;
            log_likelihood -= 0.5 * (update.SquaredNorm(e0, e1) + 2.0 * kLog2Pi);
            if (check) {
              const InnovationWhitening w = update.Whitening();
              const double n0 = w.w00 * e0, n1 = w.w10 * e0 + w.w11 * e1;
              channels[i].Add(n0);
              channels[3 + i].Add(n1);
              sample_nis += n0 * n0 + n1 * n1;
            }
          }
          x[i] += update.gain * Eigen::Vector2d(e0, e1);
        }
        log_likelihood -= 0.5 * std::log(det_product);
        if (check && counted && joint) {
          ++checked;
          outliers += sample_nis > kChiSquare6Quantile999;
        }
      }
    }
    if (check) {
      for (int c = 0; c < 6; ++c) {
        const ChannelSums& sums = channels[c];
        check->innovations[c].nis = sums.count ? sums.squares / sums.count : 0.0;
        check->innovations[c].autocorrelation =
            sums.squares > 0.0 ? sums.lagged / sums.squares : 0.0;
      }
      check->outlier_fraction = checked ? static_cast<double>(outliers) / checked : 0.0;
    }
    return log_likelihood;
  }

 private:
  static constexpr double kLog2Pi = 1.8378770664093453;
  // 99.9 % quantile of the chi-square with 6 degrees of freedom.
  static constexpr double kChiSquare6Quantile999 = 22.458;

  // The bias rows: identity, no response, as initialised.
  struct Transition {
    Eigen::Matrix<double, N, N> phi = Eigen::Matrix<double, N, N>::Identity();
    Eigen::Matrix<double, N, 1> response = Eigen::Matrix<double, N, 1>::Zero();
  };
  struct Axis {
    double position, velocity;
    Eigen::Matrix<double, N, 1> process;  // per nominal interval
  };
  // Running sums of the normalised innovations of one channel.
  struct ChannelSums {
    double squares = 0.0, lagged = 0.0, previous = 0.0;
    long count = 0;
    bool has_previous = false;
    void Add(double n) {
      squares += n * n;
      if (has_previous) lagged += n * previous;
      previous = n;
      has_previous = true;
      ++count;
    }
  };

  // The update of one axis with one measurement h x (a position, a
  // velocity, the accelerometer's F + m b) at the noise's variance: the log-likelihood's term when
  // counted and, with `channel`, its normalised innovation. False if its
  // variance is not positive.
  static bool ScalarUpdate(const Eigen::Matrix<double, N, 1>& h, double measured,
                           double noise_variance, bool counted, Eigen::Matrix<double, N, 1>* x,
                           Eigen::Matrix<double, N, N>* p, double* log_likelihood,
                           ChannelSums* channel) {
    const double e = measured - h.dot(*x);
    const Eigen::Matrix<double, N, 1> ph = *p * h;
    const double variance = h.dot(ph) + noise_variance;
    if (!(variance > 0.0)) return false;
    if (counted) {
      *log_likelihood -= 0.5 * (std::log(variance) + e * e / variance + kLog2Pi);
      if (channel) channel->Add(e / std::sqrt(variance));
    }
    const Eigen::Matrix<double, N, 1> gain = ph / variance;
    *x += gain * e;
    *p -= gain * ph.transpose();
    *p = 0.5 * (*p + p->transpose()).eval();
    return true;
  }

  const TuningSamples& samples_;
  NoiseTuningOptions options_;
  std::vector<int> interval_;    // per sample: its interval's discretisation
  std::vector<double> lengths_;  // the distinct interval lengths [s]
  std::vector<Transition> transitions_;
};

}  // namespace proxima::internal

#endif  // PROXIMA_ESTIMATION_SRC_AXIS_KALMAN_LIKELIHOOD_H_
