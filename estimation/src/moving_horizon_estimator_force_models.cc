// The MHE over the other force models, in their own unit so that the three
// instantiations compile in parallel.
#include "proxima/estimation/internal/moving_horizon_estimator_impl.h"

namespace proxima {

template class BasicMovingHorizonEstimator<ForceRateModel>;
template class BasicMovingHorizonEstimator<GaussMarkovForceModel>;

}  // namespace proxima
