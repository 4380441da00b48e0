// The simulator against the paper's mathematics: closed forms, identities, accuracy.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>

#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "sim/reference_solution.hpp"
#include "support/paper_scenario.hpp"
#include "support/sim_record.hpp"

namespace cotrack {
namespace {

using testing::paper_scenario;
using testing::record_simulation;
using testing::SimRecord;


Eigen::VectorXd thetabar(const std::vector<Pose>& shifted) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(shifted.size() - 1));
  for (std::size_t i = 1; i < shifted.size(); ++i) v(static_cast<Eigen::Index>(i - 1)) = shifted[i].theta - shifted[0].theta;
  return v;
}

TEST(Simulate, OutputTimesAreExactMultiplesOfTheOutputPeriod) {
  for (Law law : {Law::continuous, Law::sampled}) {
    Scenario s = paper_scenario(law);
    s.simulation.t_final_s = 3.0;
    s.simulation.output_period_s = 0.1;  // not a multiple of T0 = 0.04
    const SimRecord r = record_simulation(s);
    ASSERT_EQ(r.t.size(), 31u);
    for (std::size_t j = 0; j < r.t.size(); ++j) EXPECT_EQ(r.t[j], std::min(j * 0.1, 3.0));
  }
}

TEST(Simulate, PosesSatisfyMb02AndErrorSysAlongARun) {
  // Central differences of the recorded (x̃, ỹ) and (x̄, ȳ, θ̄) match (mb-02) and (error-sys)
  // evaluated with the recorded inputs; for the sampled law only inside one interval.
  for (Law law : {Law::continuous, Law::sampled}) {
    Scenario s = paper_scenario(law);
    s.simulation.t_final_s = 4.0;
    s.simulation.output_period_s = 0.04 / 16;
    const SimRecord r = record_simulation(s);
    const double h = s.simulation.output_period_s;
    double worst_mb02 = 0, worst_err = 0;
    for (std::size_t k = 1; k + 1 < r.t.size(); ++k) {
      if (law == Law::sampled && k % 16 == 0) continue;  // a sample instant: the derivative jumps
      for (std::size_t i = 0; i < r.shifted[k].size(); ++i) {
        const RotatedPosition p = rotate_into_heading(r.shifted[k + 1][i]);
        const RotatedPosition m = rotate_into_heading(r.shifted[k - 1][i]);
        const RotatedPosition d = rotated_derivative(rotate_into_heading(r.shifted[k][i]), r.inputs[k][i]);
        worst_mb02 = std::max({worst_mb02, std::abs((p.x_tilde - m.x_tilde) / (2 * h) - d.x_tilde),
                               std::abs((p.y_tilde - m.y_tilde) / (2 * h) - d.y_tilde)});
        if (i == 0) continue;
        const ErrorCoordinates ep = error_coordinates(r.shifted[k + 1][i], r.shifted[k + 1][0]);
        const ErrorCoordinates em = error_coordinates(r.shifted[k - 1][i], r.shifted[k - 1][0]);
        const ErrorCoordinates de = error_derivative(r.shifted[k][i], r.shifted[k][0], r.inputs[k][i], r.inputs[k][0]);
        worst_err = std::max({worst_err, std::abs((ep.xbar - em.xbar) / (2 * h) - de.xbar),
                              std::abs((ep.ybar - em.ybar) / (2 * h) - de.ybar),
                              std::abs((ep.thetabar - em.thetabar) / (2 * h) - de.thetabar)});
      }
    }
    // Central differences err by h²/6·|f'''| ≈ 1e-6 here; a wrong sign or term errs by O(1).
    EXPECT_LT(worst_mb02, 1e-4) << law_name(law);
    EXPECT_LT(worst_err, 1e-4) << law_name(law);
  }
}

TEST(Simulate, ContinuousHeadingErrorIsTheMatrixExponential) {
  // (CL-01): θ̄(t) = exp(−kω H t) θ̄(0).
  Scenario s = paper_scenario(Law::continuous);
  s.simulation.t_final_s = 20.0;
  s.simulation.output_period_s = 0.5;
  const SimRecord r = record_simulation(s);
  const Eigen::MatrixXd H = s.graph.H();
  const Eigen::VectorXd th0 = thetabar(r.shifted.front());
  double worst = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const Eigen::VectorXd exact = (-s.controller.gains.komega * H * r.t[k]).exp() * th0;
    worst = std::max(worst, (thetabar(r.shifted[k]) - exact).cwiseAbs().maxCoeff());
  }
  std::printf("continuous: max |θ̄ − exp(−kωHt)θ̄(0)| over [0, 20] s = %.3e\n", worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(Simulate, SampledHeadingErrorIsTheMatrixPower) {
  // (SP-CL-01): θ̄(t_{k+1}) = (I − kω T0 H) θ̄(t_k), so θ̄(t_k) = (I − kω T0 H)^k θ̄(0).
  Scenario s = paper_scenario(Law::sampled);
  s.simulation.t_final_s = 20.0;
  s.simulation.output_period_s = s.controller.period_s;
  const SimRecord r = record_simulation(s);
  const Eigen::MatrixXd A =
      Eigen::MatrixXd::Identity(4, 4) - s.controller.gains.komega * s.controller.period_s * s.graph.H();
  Eigen::VectorXd exact = thetabar(r.shifted.front());
  double worst = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const Eigen::VectorXd got = thetabar(r.shifted[k]);
    worst = std::max(worst, (got - exact).norm() / exact.norm());
    exact = A * exact;
  }
  std::printf("sampled: max relative ‖θ̄(t_k) − (I − kωT0H)^k θ̄(0)‖ over 500 samples = %.3e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(Simulate, BothLawsAgreeWithAnIndependentLongDoubleSolutionAtTwentySeconds) {
  for (Law law : {Law::continuous, Law::sampled}) {
    const Scenario s = paper_scenario(law);
    const std::vector<Pose> got = simulate_poses_at(s, 20.0);
    const std::vector<Pose> ref = testing::reference_poses_at(s, 20.0L);
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i)
      worst = std::max({worst, std::abs(got[i].x - ref[i].x), std::abs(got[i].y - ref[i].y),
                        std::abs(got[i].theta - ref[i].theta)});
    std::printf("%s law: max pose error at t = 20 s vs long-double RKF78 reference = %.3e\n",
                law_name(law), worst);
    EXPECT_LT(worst, 1e-9) << law_name(law);
  }
}

/// E(t_final) = max_i ‖e_i(t_final)‖, written from model/ so that this layer's test does
/// not lean on analysis/ (whose run metrics compute the same thing).
double final_max_error(const Scenario& s) {
  double worst = 0.0;
  simulate(s, [&](const Sample& x) {
    worst = 0.0;
    for (std::size_t i = 1; i < x.shifted_poses.size(); ++i) {
      const FormationError e = formation_error(x.shifted_poses[i], x.shifted_poses[0]);
      worst = std::max(worst, std::sqrt(e.ex * e.ex + e.ey * e.ey + e.etheta * e.etheta));
    }
  });
  return worst;
}

TEST(Convergence, BothExactLawsReachTheFormationOnThePaperScenario) {
  for (Law law : {Law::continuous, Law::sampled}) {
    const double e = final_max_error(paper_scenario(law));
    std::printf("%s law: max formation error at t = 100 s = %.3e\n", law_name(law), e);
    EXPECT_LT(e, 1e-4) << law_name(law);
  }
}

TEST(Convergence, NaiveHoldRipplesWhenTheLeaderSpeedsVaryFast) {
  // The Remark after Theorem 3: holding v0, ω0 cannot cancel a time-varying reference.
  const char* v0 = "4 + sin(0.5*t)";
  const char* w0 = "0.8 + 0.4*sin(t)";
  const double exact = final_max_error(paper_scenario(Law::sampled, v0, w0));
  const double naive = final_max_error(paper_scenario(Law::naive_hold, v0, w0));
  std::printf("fast leader: final max error, exact sampled %.3e, naive hold %.3e (ratio %.3g)\n",
              exact, naive, naive / exact);
  EXPECT_GT(naive, 100 * exact);
}

}  // namespace
}  // namespace cotrack
