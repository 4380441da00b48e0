#include "cotrack/sim/divergence.hpp"

#include <fmt/format.h>

namespace cotrack {

std::string DivergenceRule::message(double t, std::span<const Pose> shifted_poses) const {
  double worst = 0.0;
  bool finite = true;
  for (std::size_t i = 1; i < shifted_poses.size(); ++i) {
    const double e = formation_error_norm(formation_error(shifted_poses[i], shifted_poses[0]));
    if (!std::isfinite(e)) finite = false;
    else if (e > worst) worst = e;
  }
  if (!finite) return fmt::format("the state became non-finite at t = {} s", t);
  return fmt::format("the max formation error {:.3g} exceeded simulation.divergence_bound = {} at t = {} s", worst,
                     bound, t);
}

}  // namespace cotrack
