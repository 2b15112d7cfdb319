#include "linear_test_estimators.h"
#include "proxima/estimation/internal/moving_horizon_estimator_impl.h"

namespace proxima {

template class BasicMovingHorizonEstimator<testing::LinearForceModel>;

}  // namespace proxima
