// The MHE and the EKF over the linear test model, compiled once each in
// their own units (linear_test_mhe.cc, linear_test_ekf.cc), so that the
// oracle tests that use them compile in parallel with both.
#ifndef PROXIMA_TEST_ESTIMATION_LINEAR_TEST_ESTIMATORS_H_
#define PROXIMA_TEST_ESTIMATION_LINEAR_TEST_ESTIMATORS_H_

#include "linear_test_model.h"
#include "proxima/estimation/ekf_observer.h"
#include "proxima/estimation/moving_horizon_estimator.h"

namespace proxima {

extern template class BasicMovingHorizonEstimator<testing::LinearForceModel>;
extern template class BasicEkfObserver<testing::LinearForceModel>;

}  // namespace proxima

#endif  // PROXIMA_TEST_ESTIMATION_LINEAR_TEST_ESTIMATORS_H_
