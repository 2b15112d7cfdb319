#include "proxima/estimation/ekf_observer.h"

namespace proxima {

template class BasicEkfObserver<TranslationalModel>;
template class BasicEkfObserver<ForceRateModel>;
template class BasicEkfObserver<GaussMarkovForceModel>;
template class BasicEkfObserver<AccelerometerModel>;

}  // namespace proxima
