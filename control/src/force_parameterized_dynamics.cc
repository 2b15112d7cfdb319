// The discretisation of the controller's model, compiled once for every
// unit that uses it (nonlinear_mpc.h declares it extern).
#include "proxima/control/force_parameterized_model.h"
#include "proxima/models/integrators.h"

namespace proxima {

PROXIMA_DISCRETE_DYNAMICS_INSTANCE(, ForceParameterizedModel);

}  // namespace proxima
