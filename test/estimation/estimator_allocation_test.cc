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
// with a slow drift (the solver iterates; the force is estimated).
template <class Estimator>
long AllocationsPerHundredUpdates(Estimator& estimator) {
  typename Estimator::Measurement y;
  y << 0, 0, 1, 0, 0, 0, 13.2, 0, 0, 0;
  for (int k = 0; k < 100; ++k) estimator.Update(0.01 * k, y);
  const long before = g_allocations.load();
  for (int k = 100; k < 200; ++k) {
    y[0] = 1e-3 * k;
    const EstimatorSummary s = estimator.Update(0.01 * k, y);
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
    EkfForceObserver ekf(o, EstimatorParameters(1.4));
    EXPECT_EQ(AllocationsPerHundredUpdates(ekf), 0) << "EKF, covariance " << covariance;
  }
}

}  // namespace
}  // namespace proxima
