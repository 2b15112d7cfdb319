#include "linear_test_estimators.h"
#include "proxima/estimation/internal/ekf_observer_impl.h"

namespace proxima {

template class BasicEkfObserver<testing::LinearForceModel>;

}  // namespace proxima
