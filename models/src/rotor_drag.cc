#include "proxima/models/rotor_drag.h"

#include <cmath>

namespace proxima {

bool RotorDrag::IsValid(std::string* error) const {
  if (std::isfinite(horizontal) && std::isfinite(vertical) && horizontal >= 0.0 &&
      vertical >= 0.0) {
    return true;
  }
  *error = "the rotor drag coefficients drag_horizontal and drag_vertical must be finite and >= 0";
  return false;
}

}  // namespace proxima
