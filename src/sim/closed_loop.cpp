#include "cotrack/sim/closed_loop.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <string>

#include "cotrack/control/delivery_queue.hpp"
#include "cotrack/control/robot_controller.hpp"
#include "cotrack/sim/divergence.hpp"
#include "cotrack/sim/active_graph.hpp"
#include "cotrack/sim/channel.hpp"
#include "cotrack/sim/leader_path.hpp"
#include "cotrack/sim/output_schedule.hpp"
#include "cotrack/sim/sample_clock.hpp"
#include "cotrack/sim/sampling_grid.hpp"

namespace cotrack {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Dopri5 = odeint::runge_kutta_dopri5<State>;

Pose pose_at(const State& x, std::size_t node) {
  return {x[3 * node], x[3 * node + 1], x[3 * node + 2]};
}

/// A message on its way to `receiver` (DeliveryQueue: by arrival, equal arrivals as sent).
struct InFlight {
  int receiver;
  BroadcastMessage message;
};

class Simulator {
 public:
  Simulator(const Scenario& s, const std::function<void(const Sample&)>& on_output,
            const SimulationOptions& options)
      : s_(s), on_output_(on_output), options_(options), rule_{s.simulation.divergence_bound}, n_(static_cast<std::size_t>(s.num_robots())),
        hold_(s.controller.law), channel_(s.imperfections.network, s.seed),
        graph_(s.graph, s.imperfections.schedule, s.seed, s.simulation.t_final_s),
        inputs_(n_ + 1), commanded_(n_ + 1), drives_(n_ + 1, nullptr), world_(n_ + 1), shifted_(n_ + 1), segment_of_(n_ + 1, 0), traffic_(n_ + 1) {
    const Imperfections& imp = s.imperfections;
    if (hold_.continuous() && !imp.ideal())
      throw std::invalid_argument(
          "the continuous law has no sampling instants: network, sensing, clocks and graph.schedule need a sampled law");
    // An invariant, not the user's message: the scenario reader refuses Kanayama's law with a
    // graph schedule and says why, naming graph.schedule and its line (io/scenario_sections.cpp).
    if (hold_.tracks_reference() && !imp.schedule.is_static())
      throw std::invalid_argument("Simulator: Kanayama's law with a graph schedule");
    RobotControllerOptions opt;
    opt.law = s.controller.law;
    opt.gains = s.controller.gains;
    opt.tracking = s.controller.kanayama;
    opt.trigger = s.controller.trigger;
    // Only the trigger's leader predictor reads the leader's recorded poses: they are kept
    // for it alone (one per leader sample, 32 B), so other runs stay flat in memory.
    record_leader_ = !opt.trigger.periodic() && opt.trigger.predictor == TriggerPredictor::leader;
    if (record_leader_)
      // The trigger's leader predictor (T3): in closed form from the leader's poses at the two
      // instants when both are leader samples (a shared clock), else integrated. The sender
      // and its receivers call it with the same arguments, so they predict the same bits.
      opt.compensate = [this](const Pose& p, double from, double to) {
        const Pose* a = leader_pose_at(from);
        const Pose* b = leader_pose_at(to);
        return a && b ? advance_with_leader_poses(p, *a, *b) : advance_along_leader(s_.leader, p, from, to);
      };
    else if (imp.network.compensation == Compensation::leader)
      opt.compensate = [this](const Pose& p, double from, double to) {
        return advance_along_leader(s_.leader, p, from, to);
      };
    for (std::size_t i = 1; i <= n_; ++i)
      if (const auto& d = s.robots[i - 1].drive)
        drives_[i] = &*d, locate_kinks_ = s.controller.law == Law::sampled || s.controller.law == Law::kanayama_sampled;
    controllers_.reserve(n_);
    // Kanayama's law: every robot hears the leader, and only the leader (a leader-to-all star).
    const InNeighbour leader_only[] = {{0, 1.0}};
    for (std::size_t i = 1; i <= n_; ++i)
      controllers_.emplace_back(static_cast<int>(i),
                                hold_.tracks_reference() ? std::span<const InNeighbour>(leader_only)
                                                         : graph_.graph(0).in_neighbours(static_cast<int>(i)),
                                opt);
    out_.resize(graph_.num_segments());
  }

  SimulationReport run() {
    State x = initial_state();
    if (options_.outputs_at_samples && hold_.continuous())
      throw std::invalid_argument("simulate: the continuous law has no sampling instants");
    schedule_ = OutputSchedule::of(s_, options_.outputs_at_samples);
    num_outputs_ = schedule_->size();
    if (hold_.continuous()) run_continuous(x);
    else run_sampled(x);
    return report();
  }

 private:
  double output_time(std::size_t j) const { return schedule_->time(j); }

  State initial_state() const {
    State x(3 * (n_ + 1));
    const Pose& p0 = s_.leader.initial_pose();
    x[0] = p0.x, x[1] = p0.y, x[2] = p0.theta;
    for (std::size_t i = 1; i <= n_; ++i) {
      const Pose& p = s_.robots[i - 1].initial_pose;
      x[3 * i] = p.x, x[3 * i + 1] = p.y, x[3 * i + 2] = p.theta;
    }
    return x;
  }

  LeaderBroadcast broadcast(double t) const { return {t, s_.leader.v0(t), s_.leader.omega0(t)}; }

  /// Node n's true offset-shifted pose (Remark 1; the leader is unshifted).
  Pose shifted(const State& x, std::size_t n) const {
    const Pose p = pose_at(x, n);
    return n == 0 ? p : shift_by_offset(p, s_.robots[n - 1].offset);
  }

  RobotController& robot(std::size_t i) { return controllers_[i - 1]; }

  /// The leader's pose at one of its sampling instants t (recorded as it broadcast), or null.
  const Pose* leader_pose_at(double t) const {
    const auto it = std::lower_bound(leader_t_.begin(), leader_t_.end(), t);
    return it != leader_t_.end() && *it == t ? &leader_pose_[static_cast<std::size_t>(it - leader_t_.begin())]
                                             : nullptr;
  }

  /// Commands of every node at time t: the leader's reference, every robot's controller.
  void compute_inputs(const State& x, double t) {
    const LeaderBroadcast now = broadcast(t);
    inputs_[0] = commanded_[0] = {now.v0, now.omega0};  // the leader has no drive
    if (hold_.continuous()) {
      // (cont-00): every robot hears its in-neighbours' current poses and latches now.
      for (std::size_t n = 0; n <= n_; ++n) shifted_[n] = shifted(x, n);
      for (std::size_t i = 1; i <= n_; ++i) {
        RobotController& c = robot(i);
        for (const InNeighbour& nb : c.in_neighbours())
          c.receive(message_of(nb.j, 0, t, shifted_[static_cast<std::size_t>(nb.j)]));
        c.broadcast_at(0, t, shifted_[i]);
        c.latch(now);
      }
    }
    for (std::size_t i = 1; i <= n_; ++i) {
      commanded_[i] = robot(i).command(now);  // (cont-000), (cont-00), (K2), (K4)
      // The plant applies its saturation (D1)–(D3) at every instant; no drive: as commanded.
      inputs_[i] = drives_[i] ? apply_drive(*drives_[i], commanded_[i]).applied : commanded_[i];
    }
  }

  /// The closed-loop right-hand side: (mb-01) for every node under its command.
  void rhs(const State& x, State& dxdt, double t) {
    compute_inputs(x, t);
    for (std::size_t i = 0; i <= n_; ++i) {
      const Pose d = unicycle_derivative(pose_at(x, i), inputs_[i]);
      dxdt[3 * i] = d.x, dxdt[3 * i + 1] = d.y, dxdt[3 * i + 2] = d.theta;
    }
  }

  // ---- the network ------------------------------------------------------------------

  /// Receivers of node n in graph segment g (built when first needed). Kanayama's law: the
  /// leader sends to every robot, robots send nothing.
  const std::vector<int>& out_neighbours(std::size_t g, std::size_t n) {
    if (out_[g].empty()) {
      out_[g].resize(n_ + 1);
      const Digraph& d = graph_.graph(g);
      for (int i = 1; i <= static_cast<int>(n_); ++i)
        if (hold_.tracks_reference()) out_[g][0].push_back(i);
        else
          for (const InNeighbour& nb : d.in_neighbours(i)) out_[g][static_cast<std::size_t>(nb.j)].push_back(i);
    }
    return out_[g][n];
  }

  /// Node n broadcasts its sample k at τ: each message goes through the channel.
  void send(const State& x, std::size_t n, std::int64_t k, double tau) {
    const Pose truth = shifted(x, n);
    const BroadcastMessage m =
        n == 0 ? message_of(0, k, tau, truth)
               : robot(n).broadcast_at(k, tau,
                                       measured_pose(s_.imperfections.noise, s_.seed, static_cast<int>(n), k, truth));
    if (n == 0) {
      ++traffic_[0].samples;
      if (record_leader_ && (leader_t_.empty() || tau > leader_t_.back()))
        leader_t_.push_back(tau), leader_pose_.push_back(truth);
    }
    // Event-triggered broadcasting: the robot stays silent unless (T1) holds.
    if (n > 0 && !robot(n).decide_broadcast()) return;
    NodeTraffic& tr = traffic_[n];
    for (int r : out_neighbours(graph_.segment_at(tau), n)) {
      ++tr.sent;
      const Transmission t = channel_.transmit(static_cast<int>(n), r, k, tau);
      if (!t.delivered) {
        ++tr.lost;
        continue;
      }
      ++tr.delivered;
      in_flight_.push(t.arrival_s, {r, m});
    }
  }

  /// Every message that has arrived by τ reaches its receiver.
  void deliver_until(double tau) {
    in_flight_.deliver_until(tau, [this](const InFlight& f) { robot(static_cast<std::size_t>(f.receiver)).receive(f.message); });
  }

  /// Robot i latches at its sample τ, on the graph in effect then.
  void latch(std::size_t i, double tau) {
    const std::size_t g = graph_.segment_at(tau);
    if (g != segment_of_[i] && !hold_.tracks_reference()) {
      robot(i).set_in_neighbours(graph_.graph(g).in_neighbours(static_cast<int>(i)));
      segment_of_[i] = g;
    }
    robot(i).latch(broadcast(tau));
  }

  /// Sampling instant τ of the nodes in `due` (all ideal: every node, t_k = k·T0).
  void sample(const State& x, double tau, const std::vector<std::size_t>& due) {
    for (std::size_t n : due) send(x, n, next_k_[n], tau);
    deliver_until(tau);
    for (std::size_t n : due)
      if (n > 0) latch(n, tau);
  }

  double instant(std::size_t n, std::int64_t k) const {
    if (n == 0 || s_.imperfections.clocks.robots.empty())
      return sample_time(static_cast<std::size_t>(k), s_.controller.period_s);
    return sample_instant(s_.imperfections.clocks.robots[n - 1], s_.controller.period_s, k, s_.seed,
                          static_cast<int>(n));
  }

  SimulationReport report() const {
    SimulationReport r;
    r.nodes = traffic_;
    double age_sum = 0.0;
    for (std::size_t i = 1; i <= n_; ++i) {
      const ControllerCounters& c = controllers_[i - 1].counters();
      NodeTraffic& t = r.nodes[i];
      t.samples = c.samples;
      t.latched = c.latched_messages;
      t.mean_age_s = c.latched_messages ? c.sum_age_s / static_cast<double>(c.latched_messages) : 0.0;
      t.max_age_s = c.max_age_s;
      t.broadcasts = c.broadcasts;
      t.suppressed = c.suppressed;
      age_sum += c.sum_age_s;
    }
    for (const NodeTraffic& t : r.nodes) {
      r.total.sent += t.sent, r.total.delivered += t.delivered, r.total.lost += t.lost;
      r.total.samples += t.samples, r.total.latched += t.latched;
      r.total.broadcasts += t.broadcasts, r.total.suppressed += t.suppressed;
      r.total.max_age_s = std::max(r.total.max_age_s, t.max_age_s);
    }
    r.total.mean_age_s = r.total.latched ? age_sum / static_cast<double>(r.total.latched) : 0.0;
    r.intervals_without_spanning_tree = graph_.without_spanning_tree();
    r.time_without_spanning_tree_s = graph_.time_without_spanning_tree();
    return r;
  }

  // ---- outputs and integration ------------------------------------------------------

  void emit(const State& x, double t) {
    check_state(x, t);
    compute_inputs(x, t);
    for (std::size_t i = 0; i <= n_; ++i) {
      world_[i] = pose_at(x, i);
      shifted_[i] = i == 0 ? world_[i] : shift_by_offset(world_[i], s_.robots[i - 1].offset);
    }
    on_output_(Sample{t, world_, shifted_, inputs_, commanded_});
    if (options_.progress) options_.progress(t / s_.simulation.t_final_s);
  }

  /// Called at every output and after every accepted step (`step` true): the one
  /// divergence rule (sim/divergence.hpp) on the shifted poses, then the step budget.
  void check_state(const State& x, double t, bool step = false) {
    const Pose leader = pose_at(x, 0);
    for (std::size_t i = 1; i <= n_; ++i)
      if (rule_.breaks(shifted(x, i), leader)) {
        for (std::size_t n = 0; n <= n_; ++n) shifted_[n] = shifted(x, n);
        throw SimulationDiverged(t, rule_.message(t, shifted_));
      }
    if (step && ++steps_ > options_.max_steps)
      throw SimulationDiverged(t, fmt::format("the step budget of {} steps ran out at t = {} s", options_.max_steps, t));
    // Between outputs too, so that a slow (stiff) stretch still reports, and can be stopped.
    if (step && options_.progress && steps_ % 4096 == 0) options_.progress(t / s_.simulation.t_final_s);
  }

  void run_continuous(State& x) {
    // (CL-00) with the dense-output Dormand–Prince stepper.
    auto stepper = odeint::make_dense_output(s_.simulation.abs_tolerance,
                                             s_.simulation.rel_tolerance, Dopri5());
    auto system = [this](const State& xs, State& dx, double t) { rhs(xs, dx, t); };
    stepper.initialize(x, 0.0, initial_step());
    State out(x.size());
    for (std::size_t j = 0; j < num_outputs_; ++j) {
      const double t = output_time(j);
      while (stepper.current_time() < t) {
        stepper.do_step(system);
        check_state(stepper.current_state(), stepper.current_time(), true);
      }
      if (t == stepper.current_time()) out = stepper.current_state();
      else stepper.calc_state(t, out);
      emit(out, t);
    }
    x = out;
  }

  void run_sampled(State& x) {
    // (SP-CL-00) as events: the next instant is the earliest of any node's next sample
    // (samples at or after t_final are not taken, but for k = 0), the next output and t_final.
    // Between events the right-hand side is smooth and is integrated exactly to the event.
    const double t_final = s_.simulation.t_final_s;
    auto stepper = odeint::make_controlled(s_.simulation.abs_tolerance,
                                           s_.simulation.rel_tolerance, Dopri5());
    auto system = [this](const State& xs, State& dx, double t) { rhs(xs, dx, t); };
    next_k_.assign(n_ + 1, 0);
    std::vector<double> next_t(n_ + 1);
    for (std::size_t n = 0; n <= n_; ++n) next_t[n] = instant(n, 0);
    double dt = initial_step();
    std::size_t j = 0;
    double t = 0.0;
    std::vector<std::size_t> due;
    for (;;) {
      double ts = HUGE_VAL;
      for (std::size_t n = 0; n <= n_; ++n)
        if (next_t[n] < t_final || next_k_[n] == 0) ts = std::min(ts, next_t[n]);
      const double to = j < num_outputs_ ? output_time(j) : HUGE_VAL;
      const double tau = std::min({ts, to, t_final});
      if (locate_kinks_) advance_through_kinks(stepper, system, x, t, tau, dt);
      else advance(stepper, system, x, t, tau, dt);
      if (ts == tau) {
        due.clear();
        for (std::size_t n = 0; n <= n_; ++n)
          if (next_t[n] == tau) due.push_back(n);
        sample(x, tau, due);
        for (std::size_t n : due) next_t[n] = instant(n, ++next_k_[n]);
        stepper.reset();  // the right-hand side jumps at a sample: no FSAL derivative carried over
      }
      if (tau >= t_final) break;
      if (to == tau) emit(x, output_time(j++));
    }
    if (j < num_outputs_) {  // the output at t_final itself, with the commands latched there
      if (s_.imperfections.clocks.ideal()) {
        due.resize(n_ + 1);
        for (std::size_t n = 0; n <= n_; ++n) due[n] = n;
        sample(x, t_final, due);
      }
      emit(x, output_time(j));
    }
  }

  /// Error-controlled steps from t exactly to t_end (the last step is shortened to land on it).
  template <class Stepper, class System>
  void advance(Stepper& stepper, System& system, State& x, double& t, double t_end, double& dt) {
    while (t < t_end) {
      const double remaining = t_end - t;
      const bool last = dt >= remaining;
      double h = last ? remaining : dt;
      double t_try = t;
      if (stepper.try_step(system, x, t_try, h) == odeint::success) {
        t = last ? t_end : t_try;  // land exactly on t_end, whatever the rounding of t + h
        dt = last ? std::max(dt, h) : h;  // a step clipped to land must not shrink the next
        check_state(x, t, true);
      } else {
        dt = h;  // the controller proposes a smaller step
        if (!(dt > 1e-14 * std::max(1.0, std::abs(t))))
          throw SimulationDiverged(t, fmt::format("the integrator could not meet its tolerance at t = {} s "
                                                  "(step size underflow)", t));
      }
    }
  }

  // ---- saturation kinks (sampled law with drives) --------------------------------------
  //
  // Between two events of the sampled law (cont-000) every robot's command is the latched
  // feedback plus v0(t), ω0(t): a function of t alone. The saturated command of a drive is
  // smooth except where its pattern changes — for `clip` where a wheel speed (D1) crosses ±m,
  // for `keep-curvature` where (D3) crosses m or, while saturated, v or ω changes sign. The
  // integrator's error estimate is unreliable on a step across such a kink (up to 80× the
  // tolerance on the ramp case of tests/sim/drive_test.cpp), so the sampled loop stops there:
  // the pattern is compared at kKinkScan + 1 points of the interval, and the first change is
  // bisected down to adjacent doubles; the integration stops at the first one with the new
  // pattern. A kink and its undoing both inside one scan cell are missed (the step across
  // them is then only as good as the error control makes it).
  // The continuous law's commands depend on the state, not on t alone: it does not stop.

  static constexpr int kKinkScan = 8;

  /// Each drive's saturation pattern at t (the commands as at t, the feedback as latched).
  void saturation_pattern(double t, std::vector<signed char>& out) const {
    out.clear();
    const LeaderBroadcast now = broadcast(t);
    const auto sign = [](double a, double m) -> signed char { return a > m ? 1 : a < -m ? -1 : 0; };
    for (std::size_t i = 1; i <= n_; ++i) {
      const DriveSpec* d = drives_[i];
      if (!d) continue;
      const Velocity c = controllers_[i - 1].command(now);
      const double m = d->max_wheel_speed_rad_s;
      if (d->saturation == Saturation::clip) {
        const WheelSpeeds w = wheel_speeds(*d, c);
        out.push_back(sign(w.right, m));
        out.push_back(sign(w.left, m));
      } else {
        const bool sat = requested_wheel_speed(*d, c) > m;
        out.push_back(sat);
        out.push_back(sat ? sign(c.v, 0.0) : 0);
        out.push_back(sat ? sign(c.omega, 0.0) : 0);
      }
    }
  }

  /// The first time in (a, b] at which the pattern differs from the one at a; b if none found.
  double next_kink(double a, double b) {
    saturation_pattern(a, pattern_a_);
    double lo = a;
    for (int k = 1; k <= kKinkScan; ++k) {
      double hi = k == kKinkScan ? b : a + (b - a) * k / kKinkScan;
      saturation_pattern(hi, pattern_b_);
      if (pattern_b_ != pattern_a_) {
        // Bisect [lo, hi]: lo has the pattern of a, hi does not.
        for (;;) {
          const double mid = lo + (hi - lo) / 2;
          if (!(mid > lo && mid < hi)) return hi;
          saturation_pattern(mid, pattern_b_);
          if (pattern_b_ == pattern_a_) lo = mid;
          else hi = mid;
        }
      }
      lo = hi;
    }
    return b;
  }

  /// advance() from t to t_end, stopping at every saturation kink on the way.
  template <class Stepper, class System>
  void advance_through_kinks(Stepper& stepper, System& system, State& x, double& t, double t_end, double& dt) {
    while (t < t_end) {
      const double k = next_kink(t, t_end);
      advance(stepper, system, x, t, k, dt);
      if (k < t_end) stepper.reset();  // the right-hand side has a kink at k: no FSAL carried over
    }
  }

  double initial_step() const {
    return std::min(1e-3, s_.simulation.output_period_s);
  }

  const Scenario& s_;
  const std::function<void(const Sample&)>& on_output_;
  const SimulationOptions& options_;
  DivergenceRule rule_;
  std::size_t n_;
  HoldPolicy hold_;
  Channel channel_;
  ActiveGraph graph_;
  std::vector<RobotController> controllers_;  // robot i at i − 1
  std::vector<std::vector<std::vector<int>>> out_;  // per graph segment, per node: receivers
  DeliveryQueue<InFlight> in_flight_;
  std::optional<OutputSchedule> schedule_;  // set by run()
  std::size_t num_outputs_ = 0;             // schedule_->size()
  std::size_t steps_ = 0;
  std::vector<Velocity> inputs_;     // applied (after the drives)
  std::vector<Velocity> commanded_;  // the laws' commands
  std::vector<const DriveSpec*> drives_;  // robot i's drive at i; null: none (the leader at 0)
  bool locate_kinks_ = false;             // sampled law (cont-000) with a drive: stop at kinks
  std::vector<signed char> pattern_a_, pattern_b_;
  std::vector<Pose> world_;
  std::vector<Pose> shifted_;
  bool record_leader_ = false;      // the trigger's leader predictor: keep the two below
  std::vector<double> leader_t_;    // the leader's sampling instants so far (increasing)
  std::vector<Pose> leader_pose_;   // its pose at each of them
  std::vector<std::int64_t> next_k_;
  std::vector<std::size_t> segment_of_;
  std::vector<NodeTraffic> traffic_;
};

}  // namespace

SimulationReport simulate(const Scenario& scenario, const std::function<void(const Sample&)>& on_output,
                          const SimulationOptions& options) {
  return Simulator(scenario, on_output, options).run();
}

std::vector<Pose> simulate_poses_at(const Scenario& scenario, double t) {
  Scenario s = scenario;
  s.simulation.t_final_s = t;
  s.simulation.output_period_s = t;
  std::vector<Pose> last;
  simulate(s, [&](const Sample& sample) { last.assign(sample.poses.begin(), sample.poses.end()); });
  return last;
}

}  // namespace cotrack
