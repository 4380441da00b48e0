// Cross-check of the paper scenario's certificate constants against an independent NumPy
// computation (tests/analysis/constants_reference.py, run with Debian's /usr/bin/python3).
//
// The C++ side measures ω̄, T = 2π/ω̄ and μ from the paper's leader with the assumptions
// code (horizon 100 s), fixes M = 7.0, computes every constant, writes raw inputs and
// results to JSON and runs the script, which recomputes everything from the raw inputs
// (and ω̄, T, μ from the leader's closed form) and compares to 1e-10 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "cotrack/analysis/assumptions.hpp"
#include "cotrack/analysis/certificates.hpp"
#include "cotrack/graph/digraph.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack::analysis {
namespace {

using nlohmann::json;

using cotrack::testing::paper_omega0;
using cotrack::testing::paper_omega0_dot;

json num(double x) {
  if (std::isfinite(x)) return x;
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

json matrix(const Eigen::MatrixXd& A) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < A.cols(); ++j) row.push_back(A(i, j));
    rows.push_back(row);
  }
  return rows;
}

TEST(ConstantsNumpy, PaperScenarioMatchesIndependentNumpy) {
  const double horizon = 100.0;
  const Digraph graph(4, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 1, 1.0}, {1, 3, 1.0}});
  const OmegaBarCheck wb = omega_bar(paper_omega0, paper_omega0_dot, horizon);
  ASSERT_TRUE(wb.pass) << wb.note;
  const double T = default_pe_window(wb.value);
  const PECheck pe_check = pe(paper_omega0, T, horizon);
  ASSERT_TRUE(pe_check.pass) << pe_check.note;

  CertificateInputs in;
  in.H = graph.H();
  in.kv = 1.0;
  in.komega = 0.5;
  in.M = 7.0;  // fixed for this cross-check (the measured M is wired by the scenario layer)
  in.omega_bar = wb.value;
  in.T = T;
  in.mu = pe_check.value;
  in.T0 = 0.04;
  const GraphCertificate g = graph_certificate(in.H);
  const Constants c = certificate_constants(in, g);
  const SamplingBounds b = sampling_bounds(in, g, c);

  json j;
  j["inputs"] = {{"H", matrix(in.H)}, {"kv", in.kv},       {"komega", in.komega},
                 {"M", in.M},         {"omega_bar", in.omega_bar}, {"T", in.T},
                 {"mu", in.mu},       {"T0", in.T0}};
  j["leader"] = {{"kind", "paper_omega0"}, {"horizon", horizon}, {"pe_window", "2pi/omega_bar"}};
  json ev = json::array();
  for (Eigen::Index i = 0; i < g.eigenvalues_H.size(); ++i)
    ev.push_back({g.eigenvalues_H(i).real(), g.eigenvalues_H(i).imag()});
  j["cpp"]["graph"] = {{"D", matrix(g.D)},
                       {"Q", matrix(g.Q)},
                       {"eigenvalues_H", ev},
                       {"lambda_min_Q", g.lambda_min_Q},
                       {"lambda_min_D", g.lambda_min_D},
                       {"lambda_max_D", g.lambda_max_D},
                       {"norm_H", g.norm_H},
                       {"norm_DH", g.norm_DH}};
  j["cpp"]["constants"] = {{"epsilon", num(c.epsilon)}, {"gamma", num(c.gamma)}, {"C0", num(c.C0)},
                           {"C0bar", num(c.C0bar)},     {"C1", num(c.C1)},       {"C2", num(c.C2)},
                           {"C3", num(c.C3)},           {"C4", num(c.C4)},       {"C5", num(c.C5)},
                           {"L1", num(c.L1)},           {"L2", num(c.L2)},       {"L3", num(c.L3)},
                           {"sigma", num(c.sigma)},     {"h1", num(c.h1)},       {"h2", num(c.h2)},
                           {"W_at_C0", num(c.W_at_C0)}};
  j["cpp"]["bounds"] = {{"T1_star", num(b.T1_star)},     {"T2_star", num(b.T2_star)},
                        {"T2_star_a", num(b.T2_star_a)}, {"T2_star_b", num(b.T2_star_b)},
                        {"T_star", num(b.T_star)},       {"theta_limit", num(b.theta_limit)},
                        {"rho", num(b.rho)},             {"chi", num(b.chi)},
                        {"C6", num(b.C6)}};
  json kx = json::array();
  for (double r0 : {1e-6, 1e-5, 1e-4, 5e-4, 1e-3, 1.0}) {
    const KExpBound k = kexp_bound(r0, in, g, c);
    kx.push_back({{"r0", r0},
                  {"delta1", num(k.delta1)},
                  {"delta2", num(k.delta2)},
                  {"delta", num(k.delta)},
                  {"delta_bar", num(k.delta_bar)},
                  {"Delta0", num(k.Delta0)},
                  {"M0", num(k.M0)}});
  }
  j["cpp"]["kexp"] = kx;

  const std::filesystem::path file =
      std::filesystem::path(::testing::TempDir()) / "cotrack_constants_paper.json";
  {
    std::ofstream out(file);
    ASSERT_TRUE(out) << "cannot write " << file;
    out << j.dump(2) << '\n';
  }
  const std::string cmd = std::string("/usr/bin/python3 ") + COTRACK_SOURCE_DIR +
                          "/tests/analysis/constants_reference.py '" + file.string() + "'";
  std::fflush(stdout);
  const int status = std::system(cmd.c_str());
  ASSERT_NE(status, -1) << "could not run " << cmd;
  ASSERT_TRUE(WIFEXITED(status)) << cmd;
  EXPECT_EQ(WEXITSTATUS(status), 0) << "NumPy cross-check failed: " << cmd;
}

}  // namespace
}  // namespace cotrack::analysis
