// The MHE over the force-rate model, in its own unit so that the
// instantiations compile in parallel.
#include "proxima/estimation/internal/moving_horizon_estimator_impl.h"

namespace proxima {

template class BasicMovingHorizonEstimator<ForceRateModel>;

}  // namespace proxima
