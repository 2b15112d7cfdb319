#include "proxima/estimation/internal/ekf_observer_impl.h"

namespace proxima {

template class BasicEkfObserver<TranslationalModel>;
template class BasicEkfObserver<ForceRateModel>;
template class BasicEkfObserver<GaussMarkovForceModel>;
template class BasicEkfObserver<AccelerometerModel>;

}  // namespace proxima
