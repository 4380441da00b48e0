// The notes under `cotrack compare`'s table (study/compare.hpp: compare_notes): the table
// compares every law by E_2π; a law whose E on R differs from it is named with its whole
// turns, and sampled ≡ naive-hold is said when v0, ω0 are constant.

#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/study/compare.hpp"

namespace cotrack {
namespace {

std::string scenario_text(const std::string& v, const std::string& omega) {
  return "name: notes\nleader: {pose: [0, 0, 0], v: \"" + v + "\", omega: \"" + omega +
         "\"}\nrobots:\n  - {id: 1, pose: [0, 1, 0]}\ngraph: {edges: [[0, 1]]}\n"
         "controller: {law: sampled, kv: 1, komega: 0.5, period: 0.1}\nsimulation: {t_final: 10}\n";
}

CompareRun row(const std::string& law, double on_r, double wrapped) {
  CompareRun x;
  x.law = law;
  x.final_error = on_r;
  x.final_error_mod2pi = wrapped;
  return x;
}

TEST(CompareNotes, AConstantLeaderIsOneWhoseExpressionsHaveNoT) {
  EXPECT_TRUE(leader_is_constant(load_scenario_text(scenario_text("1.5", "0.3"), "c.yaml")));
  EXPECT_TRUE(leader_is_constant(load_scenario_text(scenario_text("2*pi/4", "-0.3"), "c.yaml")));
  EXPECT_FALSE(leader_is_constant(load_scenario_text(scenario_text("1.5", "0.3*sin(t)"), "c.yaml")));
  EXPECT_FALSE(leader_is_constant(load_scenario_text(scenario_text("1 + t/100", "0.3"), "c.yaml")));
}

TEST(CompareNotes, WholeTurnsOnRAreNamedAndSampledEqualsNaiveHoldOnAConstantLeader) {
  const Scenario constant = load_scenario_text(scenario_text("1.5", "0.3"), "c.yaml");
  const double six_turns = 12 * std::numbers::pi;
  const std::vector<std::string> laws = {"sampled", "kanayama", "naive-hold"};
  const std::vector<std::vector<CompareRun>> by_law = {
      {row("sampled", 2e-4, 2e-4)}, {row("kanayama", six_turns, 1.4e-14)}, {row("naive-hold", 2e-4, 2e-4)}};
  const std::vector<std::string> notes = compare_notes(constant, laws, by_law);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0].rfind("kanayama: final error 37.7 with headings on R", 0), 0u) << notes[0];
  EXPECT_NE(notes[0].find("6 whole turns (2π each) from θ0"), std::string::npos) << notes[0];
  EXPECT_NE(notes[1].find("naive-hold and sampled coincide here: the leader's v0 = 1.5 and ω0 = 0.3 are constant"),
            std::string::npos)
      << notes[1];
  // A time-varying leader: no such note; a difference that is no whole turn: no turns said.
  const Scenario varying = load_scenario_text(scenario_text("1.5", "0.3*sin(t)"), "v.yaml");
  const std::vector<std::vector<CompareRun>> odd = {
      {row("sampled", 2e-4, 2e-4)}, {row("kanayama", 5.0, 1.0)}, {row("naive-hold", 3e-4, 3e-4)}};
  const std::vector<std::string> n2 = compare_notes(varying, laws, odd);
  ASSERT_EQ(n2.size(), 1u);
  EXPECT_EQ(n2[0].find("whole turn"), std::string::npos) << n2[0];
  // Differences within the threshold (1e-3 here) are no note.
  EXPECT_TRUE(compare_notes(varying, {"sampled"}, {{row("sampled", 1e-3, 5e-4)}}).empty());
}

}  // namespace
}  // namespace cotrack
