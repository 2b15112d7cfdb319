#include "proxima/estimation/ekf_observer.h"

namespace proxima {

template class BasicEkfObserver<TranslationalModel>;

}  // namespace proxima
