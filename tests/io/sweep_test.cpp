// Sweeps: deterministic order, resume after an interruption, shards, parameter grids.

#include "support/text_files.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/run.hpp"
#include "cotrack/study/sweep.hpp"

namespace cotrack {
namespace {

namespace fs = std::filesystem;

using cotrack::testing::lines_of;
using cotrack::testing::slurp;

SweepSpec paper_spec(double t_final, std::size_t runs, std::vector<std::string> extra = {}) {
  SweepSpec spec;
  spec.load = [t_final, extra](const std::vector<std::string>& overrides) {
    std::vector<std::string> all{"simulation.t_final=" + std::to_string(t_final)};
    all.insert(all.end(), extra.begin(), extra.end());
    all.insert(all.end(), overrides.begin(), overrides.end());
    return load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>", all);
  };
  spec.runs = runs;
  spec.seed = 17;
  spec.initial_radius = 1.0;
  return spec;
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cotrack_sweep_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(SweepTest, RowsComeInRunOrderWhateverTheThreadCount) {
  SweepSpec one = paper_spec(4.0, 30), two = paper_spec(4.0, 30);
  two.threads = 2;
  Sweep(one).run(file("one.csv"), false);
  Sweep(two).run(file("two.csv"), false);
  const std::string a = slurp(file("one.csv"));
  EXPECT_EQ(a, slurp(file("two.csv")));
  const auto rows = lines_of(a);
  ASSERT_EQ(rows.size(), 31u);
  EXPECT_EQ(rows[0], "run,seed,final_error,settling_time,decay_rate,diverged,threshold");
  for (std::size_t r = 0; r < 30; ++r) EXPECT_EQ(rows[r + 1].substr(0, rows[r + 1].find(',')), std::to_string(r));
}

TEST_F(SweepTest, AnInterruptedSweepResumedEqualsAnUninterruptedOne) {
  SweepSpec spec = paper_spec(2.0, 200);
  spec.threads = 2;
  const Sweep study(spec);
  study.run(file("whole.csv"), false);
  const std::string whole = slurp(file("whole.csv"));
  // Killed halfway: the first 100 rows and half of row 101 made it to disk.
  std::size_t cut = 0;
  for (int nl = 0; nl < 101; ++nl) cut = whole.find('\n', cut) + 1;
  const std::size_t partial = cut + (whole.find('\n', cut) - cut) / 2;
  std::ofstream(file("resumed.csv"), std::ios::binary) << whole.substr(0, partial);
  const SweepReport rep = study.run(file("resumed.csv"), true);
  EXPECT_EQ(rep.already_done, 100u);
  EXPECT_EQ(rep.written, 100u);
  EXPECT_EQ(slurp(file("resumed.csv")), whole);
  // Resuming a complete file changes nothing.
  EXPECT_EQ(study.run(file("resumed.csv"), true).written, 0u);
  EXPECT_EQ(slurp(file("resumed.csv")), whole);
}

TEST_F(SweepTest, TwoShardsMergedByRunEqualTheWhole) {
  SweepSpec spec = paper_spec(2.0, 25);
  spec.graph = parse_graph_family("random:2", {});
  Sweep(spec).run(file("whole.csv"), false);
  std::vector<std::string> merged;
  for (int i = 0; i < 2; ++i) {
    SweepSpec s = spec;
    s.shard = i, s.shards = 2;
    const SweepReport rep = Sweep(s).run(file("part" + std::to_string(i) + ".csv"), false);
    EXPECT_EQ(rep.shard_runs, i == 0 ? 13u : 12u);
    const auto rows = lines_of(slurp(file("part" + std::to_string(i) + ".csv")));
    merged.insert(merged.end(), rows.begin() + 1, rows.end());
  }
  std::stable_sort(merged.begin(), merged.end(), [](const std::string& a, const std::string& b) {
    return std::stoul(a) < std::stoul(b);
  });
  auto whole = lines_of(slurp(file("whole.csv")));
  whole.erase(whole.begin());
  EXPECT_EQ(merged, whole);
}

TEST_F(SweepTest, ParametersSpanTheirGridFirstKeySlowest) {
  SweepSpec spec = paper_spec(2.0, 2);
  spec.initial_radius.reset();
  spec.params = {parse_sweep_param("controller.kv=0.5:2:3"), parse_sweep_param("controller.period=0.01:0.1:2:log")};
  const Sweep study(spec);
  EXPECT_EQ(study.total_runs(), 12u);
  study.run(file("grid.csv"), false);
  const auto rows = lines_of(slurp(file("grid.csv")));
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[0], "run,seed,controller.kv,controller.period,final_error,settling_time,decay_rate,diverged,threshold");
  EXPECT_EQ(rows[1].substr(rows[1].find(',', rows[1].find(',') + 1) + 1, 9), "0.5,0.01,");
  // The shortest text that reads back (io/csv.hpp), as run's CSVs write numbers: 0.1, not
  // 0.10000000000000001.
  EXPECT_NE(rows[3].find(",0.5,0.1,"), std::string::npos) << rows[3];
  EXPECT_NE(rows[5].find(",1.25,0.01,"), std::string::npos);
  EXPECT_NE(rows[12].find(",2,0.1,"), std::string::npos) << rows[12];
  // Without --initial the two replicates of a point are the same run.
  EXPECT_EQ(rows[1].substr(rows[1].find(',', rows[1].find(',') + 1)), rows[2].substr(rows[2].find(',', rows[2].find(',') + 1)));
}

TEST(SweepParam, LogRangesAreGeometricAndLinearOnesEndExactly) {
  // Powers of two, hand-computed: 1·16^(k/4) and 0.5·(1/16)^(k/4) are exact in binary.
  EXPECT_EQ(parse_sweep_param("k=1:16:5:log").values(), (std::vector<double>{1.0, 2.0, 4.0, 8.0, 16.0}));
  EXPECT_EQ(parse_sweep_param("k=0.5:0.03125:5:log").values(),
            (std::vector<double>{0.5, 0.25, 0.125, 0.0625, 0.03125}));
  // 0.7 … 1.7 in 9: the ends as written, the middle value √(0.7·1.7) = √1.19.
  const std::vector<double> log = parse_sweep_param("k=0.7:1.7:9:log").values();
  ASSERT_EQ(log.size(), 9u);
  EXPECT_EQ(log.front(), 0.7);
  EXPECT_EQ(log.back(), 1.7);
  EXPECT_DOUBLE_EQ(log[4], 1.0908712114635715);  // √1.19 = 1.09087121146357144…
  const std::vector<double> lin = parse_sweep_param("k=0.1:0.7:4").values();
  EXPECT_EQ(lin.front(), 0.1);
  EXPECT_EQ(lin.back(), 0.7);
  EXPECT_EQ(parse_sweep_param("k=3:5:1").values(), (std::vector<double>{3.0}));
}

TEST_F(SweepTest, MetricsMatchTheCoresRunOfTheSameScenario) {
  SweepSpec spec = paper_spec(100.0, 1);
  spec.initial_radius.reset();
  const SweepRunResult r = Sweep(spec).run_one(0);
  RunMetrics metrics;
  simulate(spec.load({}), [&](const Sample& s) { metrics.add(s.t, s.shifted_poses); });
  const RunSummary core = metrics.summary();
  EXPECT_NEAR(r.final_error, core.final_max_error, 1e-11);  // poses agree to ~1e-13
  ASSERT_TRUE(r.settling_time && core.settling_time_s);
  EXPECT_NEAR(*r.settling_time, *core.settling_time_s, 1e-9);
  ASSERT_TRUE(r.decay_rate && core.decay_rate_per_s);
  EXPECT_NEAR(*r.decay_rate, *core.decay_rate_per_s, 1e-6);
  EXPECT_FALSE(r.diverged);
}

TEST_F(SweepTest, TheContinuousLawRunsThroughTheCore) {
  SweepSpec spec = paper_spec(2.0, 3, {"controller.law=continuous"});
  spec.initial_radius.reset();  // every run is the paper's start: the core's one run below
  spec.threads = 2;
  Sweep(spec).run(file("c.csv"), false);
  const auto rows = lines_of(slurp(file("c.csv")));
  ASSERT_EQ(rows.size(), 4u);
  // The same scenario run by the core (the general simulator, as the sweep must take for the
  // continuous law) and measured over the same horizon: the rows carry its numbers, printed.
  const Scenario s = spec.load({});
  ASSERT_EQ(s.controller.law, Law::continuous);
  RunMetrics metrics(RunMetricsOptions{.horizon_s = last_output_time(s)});
  simulate(s, [&](const Sample& x) { metrics.add(x.t, x.shifted_poses); });
  const RunSummary core = metrics.summary();
  const std::string final_error = fmt::format("{:.17g}", core.final_max_error);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    // run,seed,final_error,settling_time,decay_rate,diverged,threshold
    const std::string row = rows[r];
    const std::string tail = row.substr(row.find(',', row.find(',') + 1) + 1);
    EXPECT_EQ(tail.substr(0, tail.find(',')), final_error) << row;
    const std::string flags = tail.substr(tail.rfind(',', tail.rfind(',') - 1) + 1);
    EXPECT_EQ(flags, "0,0.001") << row;  // not diverged; the default threshold
  }
  // And it is the continuous law that ran: the sampled law (cont-000) ends elsewhere.
  RunMetrics sampled(RunMetricsOptions{.horizon_s = last_output_time(s)});
  Scenario z = s;
  z.controller.law = Law::sampled;
  simulate(z, [&](const Sample& x) { sampled.add(x.t, x.shifted_poses); });
  EXPECT_NE(fmt::format("{:.17g}", sampled.summary().final_max_error), final_error);
}

TEST_F(SweepTest, BadInputIsAnInputErrorNamingItsKey) {
  for (const char* bad : {"controller.kv", "controller.kv=1:2", "controller.kv=a:2:3", "controller.kv=1:2:0",
                          "controller.kv=-1:2:3:log", "controller.kv=1:2:3:lin"}) {
    try {
      parse_sweep_param(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().key, "--param") << bad;
    }
  }
  SweepSpec spec = paper_spec(2.0, 1);
  spec.params = {parse_sweep_param("controller.nope=1:2:2")};
  try {
    Sweep s(spec);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "--param");
  }
  EXPECT_THROW(parse_initial_spec("disc:2"), InputError);
  EXPECT_THROW(parse_shard("2/2"), InputError);
  EXPECT_EQ(parse_shard("1/3"), std::make_pair(1, 3));
  // Resuming a file of another study.
  std::ofstream(file("other.csv")) << "run,seed,x\n";
  EXPECT_THROW(Sweep(paper_spec(2.0, 2)).run(file("other.csv"), true), InputError);
}

}  // namespace
}  // namespace cotrack
