#include "cotrack/sim/closed_loop.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <string>

#include "cotrack/control/laws.hpp"
#include "cotrack/sim/fleet_views.hpp"

namespace cotrack {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Dopri5 = odeint::runge_kutta_dopri5<State>;

Pose pose_at(const State& x, std::size_t node) {
  return {x[3 * node], x[3 * node + 1], x[3 * node + 2]};
}

std::vector<Offset> offsets_of(const Scenario& s) {
  std::vector<Offset> out;
  for (const RobotSpec& r : s.robots) out.push_back(r.offset);
  return out;
}

class Simulator {
 public:
  Simulator(const Scenario& s, const std::function<void(const Sample&)>& on_output,
            const SimulationOptions& options)
      : s_(s), on_output_(on_output), options_(options), views_(s.graph, s.controller.gains, offsets_of(s)),
        n_(static_cast<std::size_t>(s.num_robots())),
        latched_(n_ + 1), inputs_(n_ + 1), world_(n_ + 1), shifted_(n_ + 1) {}

  void run() {
    State x = initial_state();
    const SimulationSpec& sim = s_.simulation;
    // Output grid t_j = j·Δ; the last one is clamped to t_final against rounding.
    num_outputs_ = static_cast<std::size_t>(std::floor(sim.t_final_s / sim.output_period_s + 1e-9)) + 1;
    if (s_.controller.law == Law::continuous) {
      run_continuous(x);
    } else {
      run_sampled(x);
    }
  }

 private:
  double output_time(std::size_t j) const {
    return std::min(static_cast<double>(j) * s_.simulation.output_period_s,
                    s_.simulation.t_final_s);
  }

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

  /// Commands of every node at time t for state x, according to the law.
  void compute_inputs(const State& x, double t) {
    const LeaderBroadcast now = broadcast(t);
    inputs_[0] = {now.v0, now.omega0};
    switch (s_.controller.law) {
      case Law::continuous:
        views_.communicate_stacked(x);
        for (std::size_t i = 1; i <= n_; ++i)
          inputs_[i] = continuous_law(views_.view(static_cast<int>(i), now));  // (cont-00)
        break;
      case Law::sampled:
        for (std::size_t i = 1; i <= n_; ++i) inputs_[i] = sampled_law(latched_[i], now);  // (cont-000)
        break;
      case Law::naive_hold:
        for (std::size_t i = 1; i <= n_; ++i) inputs_[i] = naive_hold_law(latched_[i], held_);
        break;
    }
  }

  /// The closed-loop right-hand side: (mb-01) for every node under its command.
  void rhs(const State& x, State& dxdt, double t) {
    compute_inputs(x, t);
    for (std::size_t i = 0; i <= n_; ++i) {
      const double th = x[3 * i + 2];
      dxdt[3 * i] = inputs_[i].v * std::cos(th);
      dxdt[3 * i + 1] = inputs_[i].v * std::sin(th);
      dxdt[3 * i + 2] = inputs_[i].omega;
    }
  }

  /// Sampling instant: every robot latches its consensus feedback from its local view.
  void latch(const State& x, double t_k) {
    const LeaderBroadcast at_sample = broadcast(t_k);
    held_ = at_sample;
    views_.communicate_stacked(x);
    for (std::size_t i = 1; i <= n_; ++i)
      latched_[i] = consensus_feedback(views_.view(static_cast<int>(i), at_sample));
  }

  void emit(const State& x, double t) {
    check_state(x, t);
    compute_inputs(x, t);
    for (std::size_t i = 0; i <= n_; ++i) {
      world_[i] = pose_at(x, i);
      shifted_[i] = i == 0 ? world_[i] : shift_by_offset(world_[i], s_.robots[i - 1].offset);
    }
    on_output_(Sample{t, world_, shifted_, inputs_});
    if (options_.progress) options_.progress(t / s_.simulation.t_final_s);
  }

  /// Called at every output and after every accepted step (`step` true).
  void check_state(const State& x, double t, bool step = false) {
    for (double v : x) {
      if (!std::isfinite(v))
        throw SimulationDiverged(t, "the state became non-finite at t = " + std::to_string(t) + " s");
      if (std::abs(v) > options_.max_abs_state)
        throw SimulationDiverged(t, "the state exceeded " + std::to_string(options_.max_abs_state) +
                                        " at t = " + std::to_string(t) + " s");
    }
    if (step && ++steps_ > options_.max_steps)
      throw SimulationDiverged(t, "the step budget of " + std::to_string(options_.max_steps) +
                                      " steps ran out at t = " + std::to_string(t) + " s");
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
    // (SP-CL-00): latch at t_k = k·T0, integrate the smooth interval exactly to t_{k+1}.
    const double T0 = s_.controller.period_s;
    const double t_final = s_.simulation.t_final_s;
    auto stepper = odeint::make_controlled(s_.simulation.abs_tolerance,
                                           s_.simulation.rel_tolerance, Dopri5());
    auto system = [this](const State& xs, State& dx, double t) { rhs(xs, dx, t); };
    double dt = initial_step();
    std::size_t j = 0;
    double t = 0.0;
    for (std::size_t k = 0;; ++k) {
      const double t_k = static_cast<double>(k) * T0;
      if (t_k >= t_final && k > 0) break;
      t = t_k;
      latch(x, t_k);
      stepper.reset();  // the right-hand side jumps at t_k: no FSAL derivative carried over
      const double t_next = std::min(static_cast<double>(k + 1) * T0, t_final);
      for (; j < num_outputs_ && output_time(j) < t_next; ++j) {
        advance(stepper, system, x, t, output_time(j), dt);
        emit(x, output_time(j));
      }
      advance(stepper, system, x, t, t_next, dt);
      if (t_next >= t_final) break;
    }
    if (j < num_outputs_) {  // the output at t_final itself, with the commands latched there
      latch(x, t_final);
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
          throw SimulationDiverged(t, "the integrator could not meet its tolerance at t = " +
                                          std::to_string(t) + " s (step size underflow)");
      }
    }
  }

  double initial_step() const {
    return std::min(1e-3, s_.simulation.output_period_s);
  }

  const Scenario& s_;
  const std::function<void(const Sample&)>& on_output_;
  const SimulationOptions& options_;
  FleetViews views_;
  std::size_t n_;
  std::size_t num_outputs_ = 0;
  std::size_t steps_ = 0;
  std::vector<ConsensusFeedback> latched_;
  LeaderBroadcast held_;
  std::vector<Velocity> inputs_;
  std::vector<Pose> world_;
  std::vector<Pose> shifted_;
};

}  // namespace

void simulate(const Scenario& scenario, const std::function<void(const Sample&)>& on_output,
              const SimulationOptions& options) {
  Simulator(scenario, on_output, options).run();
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
