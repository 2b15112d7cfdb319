// A downstream project: links the installed libraries and uses them.
#include <cstdio>

#include "proxima/control/position_pid.h"
#include "proxima/models/integrators.h"
#include "proxima/models/translational_model.h"

int main() {
  proxima::PositionPid pid({}, 1.4);
  proxima::PositionReference reference;
  const Eigen::Vector4d u = pid.Update(Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Zero(), reference, 0.01);
  const proxima::GaussLegendre4<proxima::TranslationalModel> integrator;
  const auto p = proxima::MakeModelParameters(1.4);
  double x[9] = {0}, x_next[9];
  if (!integrator.Step(x, u.data(), p.data(), 0.01, x_next)) return 1;
  std::printf("hover thrust %.1f N, vz after 10 ms %.2e m/s\n", u[0], x_next[5]);
  return 0;
}
