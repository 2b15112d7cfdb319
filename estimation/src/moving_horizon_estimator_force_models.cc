// The MHE over the other force models, in their own unit so that the three
// instantiations compile in parallel.
#include "proxima/estimation/moving_horizon_estimator.h"

namespace proxima {

template class BasicMovingHorizonEstimator<ForceRateModel>;
template class BasicMovingHorizonEstimator<GaussMarkovForceModel>;

}  // namespace proxima
