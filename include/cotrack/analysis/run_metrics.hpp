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
// Over the samples t_0 < t_1 < … < t_m (t_m the last output time):
// - final_max_error: E(t_m);
// - peak_max_error: max_j E(t_j);
// - settling_time: the first output time after which E stays below the threshold
//   (kSettleThreshold by default): t_s, the start of the last stretch of samples with
//   E < threshold, if E(t_m) < threshold; absent otherwise;
// - decay_rate: λ of the least-squares fit ln E(t) ≈ c − λ t over the second half of the
//   run, t_j ≥ t_h with t_h = t_m / 2, using only samples with E finite and above a noise
//   floor (1e-12 by default, where rounding of poses of magnitude ~10 m starts to dominate):
//     with y_j = ln E(t_j) and n, S_t = Σ t_j, S_y = Σ y_j, S_tt = Σ t_j², S_ty = Σ t_j y_j
//     over those samples,  λ = −(n S_ty − S_t S_y) / (n S_tt − S_t²);
//   absent if n < 3 or the denominator is not positive.
//
// Memory. The settling time (a running start of the current stretch below the threshold),
// the peak (a running max) and the final values stream exactly. The fit needs t_h, so t_m,
// before the samples of the second half arrive:
// - with RunMetricsOptions::horizon_s — the planned last output time, which every engine
//   knows before it starts (sim/run.hpp: last_output_time) — the five sums are accumulated
//   as the samples come, in the order they come, over t_j ≥ horizon/2: for a run whose last
//   sample is at the horizon, the summary is bit-identical to the one computed from the
//   whole history, and nothing is held per sample (held_samples() stays 0). A run that stops
//   early (diverged) gets the fit over its samples in [horizon/2, t_m] (possibly none: no
//   decay_rate), not over [t_m/2, t_m];
// - without a horizon, (t_j, E(t_j)) of every sample is held (16 B per sample) and the fit
//   is made at the end over [t_m/2, t_m]. keep_history holds it with a horizon too, for the
//   callers that want the curve itself (times(), max_errors()).

#include <cstddef>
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
  /// The planned last output time t_m (sim/run.hpp: last_output_time): the decay fit's window
  /// [horizon/2, t_m] is then known up front and the metrics hold nothing per sample (unless
  /// keep_history). A sample after the horizon is a caller's error (std::logic_error).
  std::optional<double> horizon_s = std::nullopt;
  /// Hold (t, E(t)) of every sample even with a horizon (times(), max_errors()). Without a
  /// horizon the history is always held: the fit needs it.
  bool keep_history = false;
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
  explicit RunMetrics(RunMetricsOptions options = {});

  /// One sample: its time and its shifted poses (leader first). Times must not decrease.
  void add(double t, std::span<const Pose> shifted_poses);
  RunSummary summary() const;

  /// Whether (t, E(t)) of every sample is held: no horizon, or keep_history.
  bool holds_history() const noexcept { return holds_history_; }
  /// (t, E(t)) of every sample added so far; std::logic_error unless holds_history().
  const std::vector<double>& times() const;
  const std::vector<double>& max_errors() const;
  /// Per-sample values held (the capacity of the history): 0 with a horizon and no keep_history.
  std::size_t held_samples() const noexcept { return t_.capacity() + e_.capacity(); }

 private:
  RunMetricsOptions options_;
  bool holds_history_ = true;
  std::vector<double> t_;
  std::vector<double> e_;
  std::vector<RobotFinalError> last_;
  // Streamed: the last sample, the peak, the current stretch below the threshold.
  std::size_t count_ = 0;
  double last_t_ = 0.0, last_e_ = 0.0, peak_ = 0.0;
  std::optional<double> below_since_;
  // Streamed fit sums over t ≥ horizon/2 (with a horizon).
  double t_half_ = 0.0;
  double n_ = 0, st_ = 0, sy_ = 0, stt_ = 0, sty_ = 0;
};

}  // namespace cotrack
