// The MHE over the Gauss-Markov force model, in its own unit so that the
// instantiations compile in parallel.
#include "proxima/estimation/internal/moving_horizon_estimator_impl.h"

namespace proxima {

template class BasicMovingHorizonEstimator<GaussMarkovForceModel>;

}  // namespace proxima
