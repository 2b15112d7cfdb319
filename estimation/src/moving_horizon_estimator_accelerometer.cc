// The MHE over the accelerometer model, in its own unit so that it compiles
// in parallel with the others.
#include "proxima/estimation/internal/moving_horizon_estimator_impl.h"

namespace proxima {

template class BasicMovingHorizonEstimator<AccelerometerModel>;

}  // namespace proxima
