#pragma once
// One follower's errors at an output, the numbers of its row of errors.csv (io/run_writer.hpp)
// and of the Python module's errors:
// the formation error (ex, ey, eθ) = (x_i − x_0 − p^x_i0, y_i − y_0 − p^y_i0, θ_i − θ_0) and the
// (error-sys) coordinates (x̄, ȳ, θ̄) of its shifted pose against the leader's.

#include <cstddef>

#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/sim/run_contract.hpp"

namespace cotrack {

/// One follower's row of errors.csv at an output.
struct FollowerErrors {
  FormationError error;     ///< (ex, ey, eθ)
  ErrorCoordinates bar;     ///< (x̄, ȳ, θ̄), (error-sys)
};

/// Follower i's (1..N, the sample's index) errors at `sample`.
FollowerErrors errors_at(const Sample& sample, std::size_t i);

}  // namespace cotrack
