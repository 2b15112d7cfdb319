#include "proxima/estimation/force_estimator.h"

#include "proxima/models/name_table.h"

#include <stdexcept>

#include "proxima/estimation/ekf_observer.h"
#include "proxima/estimation/moving_horizon_estimator.h"

namespace proxima {
namespace {

template <class Estimator>
class Adapter : public ForceEstimator {
 public:
  template <class Model>
  Adapter(const EstimatorOptions& options, const Eigen::VectorXd& parameters, Model model)
      : estimator_(options, parameters, model) {}
  EstimatorSummary Update(double time, const FlightSample& sample) override {
    ToEstimatorMeasurement<Estimator>(sample, &y_, &mask_);
    return estimator_.Update(time, y_, mask_);
  }
  void Reset() override { estimator_.Reset(); }

 private:
  Estimator estimator_;
  typename Estimator::Measurement y_;
  typename Estimator::MeasurementMask mask_;
};

}  // namespace

namespace {

const NameTable<EstimatorKind> kEstimatorKindNames = {{"mhe", EstimatorKind::kMhe},
                                                      {"ekf", EstimatorKind::kEkf}};

}  // namespace

EstimatorSummary ForceEstimator::Update(double time, const Measurement& y) {
  FlightSample sample;
  sample.position = y.segment<3>(state::kPosition);
  sample.velocity = y.segment<3>(state::kVelocity);
  sample.thrust = y[6 + input::kThrust];
  sample.attitude = y.segment<3>(6 + input::kRoll);
  return Update(time, sample);
}

EstimatorKind ParseEstimatorKind(const std::string& name) {
  return ParseName(name, kEstimatorKindNames, "estimator");
}

std::string EstimatorKindName(EstimatorKind kind) { return NameOf(kind, kEstimatorKindNames); }

std::vector<std::string> EstimatorKindNames() { return NamesOf(kEstimatorKindNames); }

std::unique_ptr<ForceEstimator> MakeForceEstimator(EstimatorKind kind,
                                                   const EstimatorOptions& options, double mass,
                                                   const RotorDrag& drag) {
  std::string error;
  if (!drag.IsValid(&error)) throw std::invalid_argument(error);
  const Eigen::VectorXd parameters = EstimatorParameters(mass, drag);
  return VisitForceModel(options, [&](auto model) -> std::unique_ptr<ForceEstimator> {
    using Model = decltype(model);
    if (kind == EstimatorKind::kEkf) {
      return std::make_unique<Adapter<BasicEkfObserver<Model>>>(options, parameters, model);
    }
    return std::make_unique<Adapter<BasicMovingHorizonEstimator<Model>>>(options, parameters,
                                                                         model);
  });
}

}  // namespace proxima
