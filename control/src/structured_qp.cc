#include "proxima/control/structured_qp.h"

#include "proxima/control/internal/structured_qp_impl.h"

namespace proxima {

std::string QpStatusName(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kIterationLimit:
      return "qp_iteration_limit";
    case QpStatus::kInfeasible:
      return "qp_infeasible";
    case QpStatus::kNumericalFailure:
      return "qp_numerical_failure";
  }
  return "unknown";
}

bool QpOptions::IsValid(std::string* error) const {
  if (max_iterations < 1 || !(tolerance > 0.0)) {
    *error = "QP options need max_iterations >= 1 and tolerance > 0";
    return false;
  }
  if (active_set_budget < 0) {
    *error = "QP option active_set_budget must be >= 0";
    return false;
  }
  return true;
}

template class StructuredQpSolver<6, 4>;

}  // namespace proxima
