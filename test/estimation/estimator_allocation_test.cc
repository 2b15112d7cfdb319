// A real-time estimator update allocates nothing: every heap allocation of
// this binary (operator new and Eigen's malloc alike) goes through the
// counting malloc below.
#include <atomic>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "proxima/estimation/ekf_observer.h"
#include "proxima/estimation/force_estimator.h"
#include "proxima/estimation/moving_horizon_estimator.h"

#if defined(__SANITIZE_ADDRESS__)
#define PROXIMA_COUNTS_MALLOC 0  // the sanitizer owns malloc
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PROXIMA_COUNTS_MALLOC 0
#endif
#endif
#ifndef PROXIMA_COUNTS_MALLOC
#define PROXIMA_COUNTS_MALLOC 1
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if PROXIMA_COUNTS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
}
#endif

namespace proxima {
namespace {

// Allocations over 100 updates after 100 to fill the window, on a hover
// with a slow drift (the solver iterates; the force is estimated). With an
// accelerometer, position and velocity are on one sample in 4 (multi-rate).
template <class Estimator>
long AllocationsPerHundredUpdates(Estimator& estimator) {
  constexpr int no = Estimator::kNo;
  typename Estimator::Measurement y = Estimator::Measurement::Zero();
  y[2] = 1.0;
  y[no] = 13.2;
  if (no > 6) y[8] = 13.2 / 1.4;
  typename Estimator::MeasurementMask mask = Estimator::MeasurementMask::Constant(true);
  for (int k = 0; k < 100; ++k) estimator.Update(0.01 * k, y);
  const long before = g_allocations.load();
  for (int k = 100; k < 200; ++k) {
    y[0] = 1e-3 * k;
    if (no > 6) mask.template head<6>().setConstant(k % 4 == 0);
    const EstimatorSummary s = estimator.Update(0.01 * k, y, mask);
    EXPECT_NE(s.status, EstimatorStatus::kSolverFailure) << s.message;
  }
  return g_allocations.load() - before;
}

TEST(EstimatorAllocation, TheCounterSeesEigenAndNew) {
  if (!PROXIMA_COUNTS_MALLOC) GTEST_SKIP() << "the sanitizer owns malloc";
  long before = g_allocations.load();
  Eigen::VectorXd v(100);
  v.setZero();
  EXPECT_EQ(g_allocations.load() - before, 1);
  before = g_allocations.load();
  std::vector<double> w(100, v[0]);
  EXPECT_EQ(g_allocations.load() - before, 1);
  EXPECT_EQ(w.size(), 100u);
}

TEST(EstimatorAllocation, RealTimeUpdatesAllocateNothing) {
  if (!PROXIMA_COUNTS_MALLOC) GTEST_SKIP() << "the sanitizer owns malloc";
  for (bool covariance : {false, true}) {
    EstimatorOptions o = DefaultEstimatorOptions(1.4);
    o.compute_covariance = covariance;
    MovingHorizonEstimator mhe(o, EstimatorParameters(1.4));
    EXPECT_EQ(AllocationsPerHundredUpdates(mhe), 0) << "MHE, covariance " << covariance;
    BasicMovingHorizonEstimator<ForceRateModel> rate(WithForceModel(o, ForceModel::kForceRate),
                                                     EstimatorParameters(1.4));
    EXPECT_EQ(AllocationsPerHundredUpdates(rate), 0) << "force-rate MHE";
    BasicMovingHorizonEstimator<AccelerometerModel> imu(WithAccelerometer(o),
                                                        EstimatorParameters(1.4));
    EXPECT_EQ(AllocationsPerHundredUpdates(imu), 0) << "accelerometer MHE";
    BasicEkfObserver<AccelerometerModel> imu_ekf(WithAccelerometer(o), EstimatorParameters(1.4));
    EXPECT_EQ(AllocationsPerHundredUpdates(imu_ekf), 0) << "accelerometer EKF";
    EkfForceObserver ekf(o, EstimatorParameters(1.4));
    EXPECT_EQ(AllocationsPerHundredUpdates(ekf), 0) << "EKF, covariance " << covariance;
  }
}

}  // namespace
}  // namespace proxima
