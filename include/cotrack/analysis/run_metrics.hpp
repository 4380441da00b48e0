#pragma once
// Summary metrics of one run, accumulated sample by sample.
//
// A sample is plain data — a time and the fleet's offset-shifted poses (index 0 the leader,
// i = 1..N follower i shifted by its offset p_i0, as the simulator and the fleet engine both
// hold them) — so any engine, or a recorded run, can feed it.
//
// Formation error of follower i at time t (the world-frame reading of (aim-00) with the
// offsets of Remark 1):  e_i = (x_i − x_0 − p^x_i0, y_i − y_0 − p^y_i0, θ_i − θ_0),
// and the fleet's max formation error  E(t) = max_i ‖e_i(t)‖₂.
//
// - final_max_error: E at the last output time;
// - settling_time: the first output time after which E stays below the threshold
//   (kSettleThreshold by default); absent if E is not below it at the end;
// - decay_rate: λ of the least-squares fit ln E(t) ≈ c − λ t over the second half of the
//   run, using only samples with E above a noise floor (1e-12 by default, where rounding
//   of poses of magnitude ~10 m starts to dominate); absent if fewer than 3 such samples.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack {

/// The max formation error below which a run counts as settled: the default of the run
/// metrics (so summary.json's settling_threshold) and of the sampling-limit search's
/// convergence criterion. Named once so that every report states the same number.
inline constexpr double kSettleThreshold = 1e-3;

struct RunMetricsOptions {
  double settle_threshold = kSettleThreshold;
  double noise_floor = 1e-12;
};

struct RobotFinalError {
  int id = 0;
  FormationError error;
  double norm = 0.0;
};

struct RunSummary {
  double t_final_s = 0.0;        ///< last output time
  double final_max_error = 0.0;  ///< E(t_final)
  double peak_max_error = 0.0;   ///< max over the run of E(t)
  std::vector<RobotFinalError> final_errors;
  double settling_threshold = kSettleThreshold;  ///< the threshold settling_time_s refers to
  std::optional<double> settling_time_s;
  std::optional<double> decay_rate_per_s;
  std::size_t num_samples = 0;
};

/// E(t) = max_i ‖e_i‖ over the followers of one sample's shifted poses (leader first).
double max_formation_error(std::span<const Pose> shifted_poses);

class RunMetrics {
 public:
  explicit RunMetrics(RunMetricsOptions options = {}) : options_(options) {}

  /// One sample: its time and its shifted poses (leader first).
  void add(double t, std::span<const Pose> shifted_poses);
  RunSummary summary() const;

  /// (t, E(t)) of every sample added so far.
  const std::vector<double>& times() const noexcept { return t_; }
  const std::vector<double>& max_errors() const noexcept { return e_; }

 private:
  RunMetricsOptions options_;
  std::vector<double> t_;
  std::vector<double> e_;
  std::vector<RobotFinalError> last_;
};

}  // namespace cotrack
