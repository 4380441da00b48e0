#include "cotrack/runtime/monitor_rules.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "cotrack/analysis/quantile.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/analysis_json.hpp"
#include "cotrack/model/drive.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/fleet_monitor.hpp"
#include "cotrack/sim/run.hpp"

namespace cotrack::runtime {
namespace {

constexpr double kRuleEps = 1e-9;           // stamps are integer nanoseconds
constexpr double kBreakingError_m = 0.1;    // docs/robustness.md's breaking point

nlohmann::ordered_json number_or_null(std::optional<double> v) {
  return v && std::isfinite(*v) ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

/// E(k·T0) of the library's run of `s`, k = 0.. (NaN where the run gave none).
std::vector<double> twin_errors(const Scenario& s) {
  RunOptions o;
  o.outputs_at_samples = true;
  const RunRecord rec = simulate_run(s, o);
  const double T0 = s.controller.period_s;
  std::vector<double> E;
  std::vector<Pose> shifted(static_cast<std::size_t>(rec.nodes));
  for (std::size_t j = 0; j < rec.t.size(); ++j) {
    const double kd = rec.t[j] / T0;
    const double k = std::round(kd);
    if (std::abs(kd - k) > 1e-9 * std::max(1.0, k)) continue;  // t_K = t_final off the grid
    for (int r = 0; r < rec.nodes; ++r) {
      const Pose& p = rec.poses[j * static_cast<std::size_t>(rec.nodes) + static_cast<std::size_t>(r)];
      shifted[static_cast<std::size_t>(r)] = r == 0 ? p : shift_by_offset(p, s.robots[static_cast<std::size_t>(r - 1)].offset);
    }
    const auto ki = static_cast<std::size_t>(k);
    if (E.size() <= ki) E.resize(ki + 1, std::nan(""));
    E[ki] = max_formation_error(shifted);
  }
  return E;
}

}  // namespace

Scenario twin_scenario(const Scenario& s, const TheoryOptions& options) {
  Scenario twin = s;
  if (options.fleet_loss && options.fleet_loss->probability > 0) {
    // As `cotrack launch`'s reference: the nodes drop on receipt with the simulator's channel,
    // on the same key (sender, receiver, k) and seed, so the twin loses the same messages.
    twin.imperfections.network.loss_model = LossModel::bernoulli;
    twin.imperfections.network.loss_probability = options.fleet_loss->probability;
    twin.seed = options.fleet_loss->seed;
  }
  return twin;
}

double empirical_limit_of_analysis(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot read the file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError({path, 0, ""}, fmt::format("not JSON: {}", e.what()));
  }
  const auto s = j.find("sampling");
  if (s == j.end() || !s->is_object()) throw InputError({path, 0, "sampling"}, "missing (is it `cotrack analyze --json`?)");
  const auto l = s->find("empirical_limit");
  if (l == s->end() || !l->is_number() || !(l->get<double>() > 0))
    throw InputError({path, 0, "sampling.empirical_limit"},
                     "missing or not a positive number (analyze found none: run it without --no-empirical)");
  return l->get<double>();
}

void read_breaking_point(const std::string& path, TheoryOptions& options) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot read the file");
  std::string line;
  if (!std::getline(in, line)) throw InputError({path, 1, ""}, "empty: expected a `cotrack sweep` CSV");
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) head.push_back(c);
  }
  const auto col = [&](const std::string& name) -> std::ptrdiff_t {
    const auto it = std::find(head.begin(), head.end(), name);
    return it == head.end() ? -1 : it - head.begin();
  };
  const std::ptrdiff_t loss = col("network.loss"), delay = col("network.delay"), err = col("final_error");
  if (err < 0) throw InputError({path, 1, "final_error"}, "no final_error column: expected a `cotrack sweep` CSV");
  if ((loss < 0) == (delay < 0))
    throw InputError({path, 1, "network.loss"}, "expected exactly one of the columns network.loss, network.delay");
  const std::ptrdiff_t x = loss >= 0 ? loss : delay;
  std::map<double, std::vector<double>> by_value;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() != head.size())
      throw InputError({path, n, ""}, fmt::format("{} cells, the header has {}", cells.size(), head.size()));
    try {
      std::size_t used = 0;
      const double v = std::stod(cells[static_cast<std::size_t>(x)], &used);
      const double e = std::stod(cells[static_cast<std::size_t>(err)]);
      by_value[v].push_back(e);
    } catch (const std::exception&) {
      throw InputError({path, n, head[static_cast<std::size_t>(x)]}, "expected numbers");
    }
  }
  for (const auto& [v, errors] : by_value)
    if (quantile(errors, 0.5) > kBreakingError_m) {
      (loss >= 0 ? options.loss_breaking_point : options.delay_breaking_point_s) = v;
      return;
    }
}

MonitorTheory::MonitorTheory(const Scenario& s, const std::vector<int>& senders, const TheoryOptions& options)
    : scenario_(s), options_(options), T0_(s.controller.period_s) {
  analysis::AnalyzeOptions ao;
  ao.empirical_limit = false;  // the empirical limit is analyze's to search (--analysis reads it)
  analysis_ = analysis::analyze_scenario(s, ao);
  if (analysis_.constants) {
    lyapunov_monitor_.emplace(s, analysis_);
    // Rule lyapunov watches the claims the library proves for this run; none: why not, each.
    const analysis::LyapunovChecks& c = lyapunov_monitor_->checks();
    if (!c.omega_nonincreasing.applies && !c.v0_contraction.applies && !c.kexp_bound.applies)
      for (const analysis::ClaimCheck* k : {&c.v0_contraction, &c.omega_nonincreasing, &c.kexp_bound})
        lyapunov_why_not_ += (lyapunov_why_not_.empty() ? "" : "; ") + k->why_not;
  } else {
    for (const std::string& u : analysis_.unavailable) lyapunov_reason_ += (lyapunov_reason_.empty() ? "" : "; ") + u;
    lyapunov_why_not_ = "no Lyapunov functions: " + lyapunov_reason_;
  }
  age_bad_.assign(senders.size(), false);
  for (int j : senders) senders_.push_back(SenderTheory{.robot = j});
  heard_k_.resize(senders.size());
  interval_bad_.assign(senders.size(), false);
  loss_bad_.assign(senders.size(), false);
  const analysis::PECheck& pe = analysis_.assumptions.pe;
  if (pe.pass && pe.T > 0) {
    pe_T_ = pe.T;
    pe_mu_ = pe.value;
    pe_intervals_ = static_cast<std::int64_t>(std::ceil(pe.T / T0_ - 1e-9));
  }
  max_wheel_.assign(static_cast<std::size_t>(s.num_robots()), 0.0);
  saturated_.assign(static_cast<std::size_t>(s.num_robots()), false);
  if (s.bodies.safety_radius_m) bodies_.emplace(s.bodies, s.num_robots());
  if (options.twin) {
    // In the background, so the monitor's readers are up before a fleet starting at once
    // sends its first samples; joined at the first comparison.
    twin_future_ = std::async(std::launch::async, [s = twin_scenario(s, options), lim = options.twin_limit]() {
      Twin t;
      try {
        t.E = twin_errors(s);
        if (lim) {
          t.limit = *lim;
          t.limit_source = "--twin-limit";
        } else {
          Scenario old = s;
          old.imperfections.network.delay_s = {s.controller.period_s, s.controller.period_s};
          const std::vector<double> E_old = twin_errors(old);
          double d = 0;
          for (std::size_t k = 0; k < std::min(t.E.size(), E_old.size()); ++k)
            if (std::isfinite(t.E[k]) && std::isfinite(E_old[k])) d = std::max(d, std::abs(E_old[k] - t.E[k]));
          t.limit = d / 10;
          t.limit_source = fmt::format("a tenth of {:.6g}, the largest |E| difference of data one sample old "
                                       "(the twin again with network.delay = T0)", d);
          if (!(t.limit > 0)) t.why_not = "data one sample old costs nothing here: give --twin-limit";
        }
      } catch (const std::exception& e) {
        t.E.clear();
        t.why_not = e.what();
      }
      return t;
    });
  }
}

MonitorTheory::~MonitorTheory() {
  if (twin_future_.valid()) twin_future_.wait();
}

const MonitorTheory::Twin& MonitorTheory::twin() const {
  if (!twin_) {
    if (twin_future_.valid())
      twin_ = twin_future_.get();
    else
      twin_ = Twin{.why_not = "not run (--no-twin)"};
  }
  return *twin_;
}

std::optional<double> MonitorTheory::twin_limit() const {
  const Twin& t = twin();
  return t.why_not.empty() ? std::optional<double>(t.limit) : std::nullopt;
}

std::optional<double> MonitorTheory::sampling_limit_s() const noexcept {
  if (options_.empirical_limit_s) return options_.empirical_limit_s;
  return analysis_.theta_limit;
}

void MonitorTheory::fire(std::vector<MonitorEvent>& out, double t, int robot, const char* rule, double value,
                         double limit, std::string detail) {
  out.push_back(MonitorEvent{t, robot, rule, value, limit, std::move(detail)});
}

void MonitorTheory::on_broadcast(std::size_t i, std::int64_t k, double stamp_s, std::optional<double> interval_s,
                                 double age_s, std::vector<MonitorEvent>& out) {
  SenderTheory& st = senders_[i];
  if (std::isfinite(age_s)) {
    st.ages_s.push_back(age_s);
    if (options_.delay_breaking_point_s) {
      if (age_s > *options_.delay_breaking_point_s + kRuleEps) {
        ++v_age_;
        if (!age_bad_[i]) fire(out, stamp_s, st.robot, "age", age_s, *options_.delay_breaking_point_s);
        age_bad_[i] = true;
      } else {
        age_bad_[i] = false;
      }
    }
  }
  if (interval_s) {
    st.max_interval_s = std::max(st.max_interval_s, *interval_s);
    if (const std::optional<double> lim = sampling_limit_s()) {
      if (*interval_s > *lim + kRuleEps) {
        ++v_sampling_;
        if (!interval_bad_[i]) fire(out, stamp_s, st.robot, "sampling", *interval_s, *lim);
        interval_bad_[i] = true;
      } else {
        interval_bad_[i] = false;
      }
    }
  }
  std::deque<std::int64_t>& heard = heard_k_[i];
  if (!heard.empty()) st.missing += static_cast<std::uint64_t>(k - heard.back() - 1);
  ++st.heard;
  heard.push_back(k);
  while (heard.front() <= k - kLossWindow) heard.pop_front();
  // A full window once kLossWindow indices passed since the first heard (heard + missing of them).
  if (static_cast<std::int64_t>(st.heard + st.missing) >= kLossWindow) {
    const double rate = 1.0 - static_cast<double>(heard.size()) / static_cast<double>(kLossWindow);
    st.max_window_loss = std::max(st.max_window_loss, rate);
    if (options_.loss_breaking_point) {
      if (rate > *options_.loss_breaking_point + kRuleEps) {
        ++v_loss_;
        if (!loss_bad_[i]) fire(out, stamp_s, st.robot, "loss", rate, *options_.loss_breaking_point);
        loss_bad_[i] = true;
      } else {
        loss_bad_[i] = false;
      }
    }
  }
}

void MonitorTheory::on_command(int robot, double t_s, const Velocity& command, std::vector<MonitorEvent>& out) {
  if (robot < 1 || robot > scenario_.num_robots()) return;
  const auto r = static_cast<std::size_t>(robot - 1);
  const std::optional<DriveSpec>& drive = scenario_.robots[r].drive;
  if (!drive) return;
  ++commands_;
  const double w = requested_wheel_speed(*drive, command);
  max_wheel_[r] = std::max(max_wheel_[r], w);
  if (w > drive->max_wheel_speed_rad_s * (1 + kRuleEps)) {
    ++v_saturation_;
    if (!saturated_[r]) fire(out, t_s, robot, "saturation", w, drive->max_wheel_speed_rad_s);
    saturated_[r] = true;
  } else {
    saturated_[r] = false;
  }
}

void MonitorTheory::on_sample(std::int64_t k, const Sample& s, double max_error, std::vector<MonitorEvent>& out) {
  const double t = s.t;
  if (lyapunov_monitor_) {
    const analysis::LyapunovChecks before = lyapunov_monitor_->checks();
    lyapunov_rows_.push_back(lyapunov_monitor_->add(s));
    check_lyapunov(before, lyapunov_rows_.back(), out);
  }
  // pe: the trapezoid over the last pe_intervals_ intervals of the leader's ω0 at t_k.
  if (pe_mu_) {
    const double w = s.inputs[0].omega;
    omega0_sq_.push_back(w * w);
    if (static_cast<std::int64_t>(omega0_sq_.size()) > pe_intervals_ + 1) omega0_sq_.pop_front();
    if (static_cast<std::int64_t>(omega0_sq_.size()) == pe_intervals_ + 1) {
      double integral = 0;
      for (std::size_t m = 1; m < omega0_sq_.size(); ++m) integral += 0.5 * T0_ * (omega0_sq_[m - 1] + omega0_sq_[m]);
      if (integral < pe_min_) pe_min_ = integral, pe_min_at_ = t;
      if (integral < *pe_mu_) {
        ++v_pe_;
        if (!pe_bad_) fire(out, t, 0, "pe", integral, *pe_mu_);
        pe_bad_ = true;
      } else {
        pe_bad_ = false;
      }
    }
  }
  // approach: a new close approach of BodyMetrics (distance below 2ρ).
  if (bodies_) {
    bodies_->add(t, s.poses);
    const BodiesSummary b = bodies_->summary();
    const double limit = 2 * *scenario_.bodies.safety_radius_m;
    for (std::size_t a = approaches_seen_; a < b.approaches.size(); ++a) {
      const CloseApproach& c = b.approaches[a];
      const Pose& p = s.poses[static_cast<std::size_t>(c.i)];
      const Pose& q = s.poses[static_cast<std::size_t>(c.j)];
      fire(out, t, c.i, "approach", std::hypot(p.x - q.x, p.y - q.y), limit);
    }
    approaches_seen_ = b.approaches.size();
    for (const CloseApproach& c : b.approaches) v_approach_ += !c.to_s ? 1 : 0;  // samples inside one
  }
  // twin
  if (options_.twin) {
    const Twin& tw = twin();
    if (tw.why_not.empty() && k >= 0 && static_cast<std::size_t>(k) < tw.E.size() &&
        std::isfinite(tw.E[static_cast<std::size_t>(k)])) {
      const double d = std::abs(max_error - tw.E[static_cast<std::size_t>(k)]);
      ++twin_compared_;
      if (d > twin_max_diff_) twin_max_diff_ = d, twin_max_at_ = t;
      if (d > tw.limit) {
        ++v_twin_;
        if (!twin_bad_) fire(out, t, 0, "twin", d, tw.limit);
        twin_bad_ = true;
      } else {
        twin_bad_ = false;
      }
    }
  }
}

void MonitorTheory::check_lyapunov(const analysis::LyapunovChecks& before, const analysis::LyapunovRow& row,
                                   std::vector<MonitorEvent>& out) {
  if (!lyapunov_applies()) return;
  const analysis::LyapunovChecks& now = lyapunov_monitor_->checks();
  // The library's comparison of this sample, if one of the claims that apply made one: its
  // margin is (left side − right side), so the right side is the left − the margin.
  struct Claim {
    const analysis::ClaimCheck& was;
    const analysis::ClaimCheck& is;
    double left;
    const char* name;
    bool ratio;  ///< the K-exponential check's margin is norm/bound − 1
  };
  const Claim claims[] = {
      {before.v0_contraction, now.v0_contraction, row.V0, "V0(t_k+m) <= rho^2m V0(t_k) (sp-rho)", false},
      {before.omega_nonincreasing, now.omega_nonincreasing, row.Omega, "Omega non-increasing (der-omega)", false},
      {before.kexp_bound, now.kexp_bound, row.norm, "norm <= M0 exp(-C3 t) (Theorem 2)", true},
  };
  bool compared = false, broken = false;
  for (const Claim& c : claims) {
    if (!c.is.applies || c.is.comparisons == c.was.comparisons) continue;
    compared = true;
    if (c.is.violations == c.was.violations) continue;
    ++v_lyapunov_;
    if (!lyapunov_bad_ && !broken)
      fire(out, row.t, 0, "lyapunov", c.left, c.ratio ? row.kexp_bound : c.left - c.is.last_margin, c.name);
    broken = true;
  }
  if (compared) lyapunov_bad_ = broken;
}

nlohmann::ordered_json MonitorTheory::lyapunov_rule_json() const {
  nlohmann::ordered_json claims = nlohmann::ordered_json::array();
  if (lyapunov_monitor_) {
    const analysis::LyapunovChecks& c = lyapunov_monitor_->checks();
    if (c.v0_contraction.applies) claims.push_back("v0_contraction");
    if (c.omega_nonincreasing.applies) claims.push_back("omega_nonincreasing");
    if (c.kexp_bound.applies) claims.push_back("kexp_bound");
  }
  nlohmann::ordered_json r = {{"applies", lyapunov_applies()}, {"claims", claims}};
  if (!lyapunov_applies()) r["why_not"] = lyapunov_why_not_;
  return r;
}

std::uint64_t MonitorTheory::violations(const std::string& rule) const {
  if (rule == "age") return v_age_;
  if (rule == "lyapunov") return v_lyapunov_;
  if (rule == "sampling") return v_sampling_;
  if (rule == "loss") return v_loss_;
  if (rule == "pe") return v_pe_;
  if (rule == "saturation") return v_saturation_;
  if (rule == "approach") return v_approach_;
  if (rule == "twin") return v_twin_;
  return 0;
}

nlohmann::ordered_json MonitorTheory::summary_json() const {
  nlohmann::ordered_json j;
  if (lyapunov_monitor_) {
    nlohmann::ordered_json l = {{"available", true}, {"samples", lyapunov_rows_.size()}};
    if (!lyapunov_rows_.empty()) {
      const analysis::LyapunovRow& r = lyapunov_rows_.back();
      l["final"] = {{"t_s", r.t}, {"V0", r.V0}, {"V1", r.V1}, {"W1", r.W1}, {"W3", r.W3}, {"Omega", r.Omega},
                    {"norm", r.norm}, {"kexp_bound", r.kexp_bound}};
    }
    l["checks"] = lyapunov_checks_json(lyapunov_monitor_->checks());
    l["rule"] = lyapunov_rule_json();
    j["lyapunov"] = l;
  } else {
    j["lyapunov"] = {{"available", false}, {"reason", lyapunov_reason_}, {"rule", lyapunov_rule_json()}};
  }
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (const SenderTheory& st : senders_) {
    const std::optional<double> lim = sampling_limit_s();
    per.push_back({{"robot", st.robot},
                   {"max_interval_s", st.max_interval_s},
                   {"max_interval_over_T0", st.max_interval_s / T0_},
                   {"max_interval_over_limit", lim ? nlohmann::ordered_json(st.max_interval_s / *lim) : nullptr},
                   {"sample_indices_heard", st.heard},
                   {"sample_indices_missing", st.missing},
                   {"loss_rate", st.heard + st.missing ? static_cast<double>(st.missing) /
                                                              static_cast<double>(st.heard + st.missing)
                                                        : 0.0},
                   {"max_window_loss", st.max_window_loss}});
  }
  j["sampling_limits"] = {{"T0_s", T0_},
                          {"theta_limit_s", number_or_null(analysis_.theta_limit)},
                          {"empirical_limit_s", number_or_null(options_.empirical_limit_s)},
                          {"limit_used", options_.empirical_limit_s ? "empirical (--analysis)" : "theta limit"},
                          {"loss_breaking_point", number_or_null(options_.loss_breaking_point)},
                          {"delay_breaking_point_s", number_or_null(options_.delay_breaking_point_s)},
                          {"loss_window", kLossWindow},
                          {"senders", per}};
  {
    // Per edge j → i: the ages of j's broadcasts as the monitor received them (every edge out
    // of j shares them: the monitor sees one copy, not each receiver's).
    nlohmann::ordered_json edges = nlohmann::ordered_json::array();
    for (const Edge& e : scenario_.graph.edges())
      for (const SenderTheory& st : senders_)
        if (st.robot == e.from)
          edges.push_back({{"from", e.from},
                           {"to", e.to},
                           {"ages", st.ages_s.size()},
                           {"max_age_s", number_or_null(quantile(st.ages_s, 1.0))},
                           {"p99_age_s", number_or_null(quantile(st.ages_s, 0.99))}});
    j["age"] = {{"delay_breaking_point_s", number_or_null(options_.delay_breaking_point_s)},
                {"checked", options_.delay_breaking_point_s.has_value()},
                {"edges", edges}};
  }
  j["pe"] = {{"T_s", number_or_null(pe_T_)},
             {"mu", number_or_null(pe_mu_)},
             {"window_intervals", pe_intervals_},
             {"min_integral", pe_min_ < HUGE_VAL ? nlohmann::ordered_json(pe_min_) : nullptr},
             {"min_at_s", pe_min_at_},
             {"checked", pe_mu_.has_value()}};
  if (scenario_.any_drive()) {
    nlohmann::ordered_json robots = nlohmann::ordered_json::array();
    for (std::size_t r = 0; r < max_wheel_.size(); ++r)
      if (const auto& d = scenario_.robots[r].drive)
        robots.push_back({{"robot", scenario_.robots[r].id},
                          {"max_requested_wheel_speed_rad_s", max_wheel_[r]},
                          {"max_wheel_speed_rad_s", d->max_wheel_speed_rad_s}});
    j["saturation"] = {{"commands", commands_}, {"robots", robots}};
  }
  if (bodies_) {
    const BodiesSummary b = bodies_->summary();
    j["approach"] = {{"safety_radius_m", *scenario_.bodies.safety_radius_m},
                     {"min_distance_m", number_or_null(b.min_distance_m)},
                     {"min_distance_at_s", b.min_distance_at_s},
                     {"approaches", b.approaches.size()}};
  }
  if (options_.twin) {
    const Twin& tw = twin();
    if (tw.why_not.empty())
      j["twin"] = {{"available", true},
                   {"limit", tw.limit},
                   {"limit_source", tw.limit_source},
                   {"samples_compared", twin_compared_},
                   {"max_difference", twin_max_diff_},
                   {"max_difference_at_s", twin_max_at_}};
    else
      j["twin"] = {{"available", false}, {"reason", tw.why_not}};
    // What loss the twin ran with, and what the monitor measured on the wire that it does not
    // model (rule loss).
    const Scenario ts = twin_scenario(scenario_, options_);
    double wire = 0;
    for (const SenderTheory& st : senders_) wire = std::max(wire, st.max_window_loss);
    const NetworkSpec& net = ts.imperfections.network;
    j["twin"]["loss_modelled"] = !net.has_loss()                        ? nlohmann::ordered_json(0.0)
                                 : net.loss_model == LossModel::bernoulli ? nlohmann::ordered_json(net.loss_probability)
                                                                          : nlohmann::ordered_json(nullptr);
    j["twin"]["loss_source"] = options_.fleet_loss && options_.fleet_loss->probability > 0
                                   ? "--loss, --seed (the nodes' receive step)"
                               : net.has_loss() ? "the scenario's network section"
                                                : "none";
    j["twin"]["wire_loss_max_window"] = wire;
  }
  return j;
}

}  // namespace cotrack::runtime
