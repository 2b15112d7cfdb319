#ifndef PROXIMA_MODELS_CONSTANTS_H_
#define PROXIMA_MODELS_CONSTANTS_H_

namespace proxima {

/// Standard gravity [m/s^2]. The only place gravity is defined.
inline constexpr double kGravity = 9.80665;

}  // namespace proxima

#endif  // PROXIMA_MODELS_CONSTANTS_H_
