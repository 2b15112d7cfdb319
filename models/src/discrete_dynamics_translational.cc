// The discretisation of TranslationalModel, compiled once for every unit that uses it
// (integrators.h declares it extern).
#include "proxima/models/integrators.h"

namespace proxima {

PROXIMA_DISCRETE_DYNAMICS_INSTANCE(, TranslationalModel);

}  // namespace proxima
