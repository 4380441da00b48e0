// cotrack_fleet_run: the large-fleet driver of scripts/bench (and a tool for large runs).
//
//   cotrack_fleet_run --robots N --periods K [--seed S] [--threads T] [--nodes M]
//                     [--record 0,1,2 --record-out F.csv] [--summary F.json]
//                     [--dump-setup PREFIX] [--dump-at K2 --dump-file F] [--floor]
//   cotrack_fleet_run --paper [--nodes M]      accuracy of the paper scenario at t = 20 s
//
// The fleet: the paper's leader and generate_fleet() (sim/generated_fleet.hpp) — N
// followers with zero offsets, initial positions uniform in a disc of radius 2 around the
// leader's, headings uniform in (−π, π], on random:3 (seeded) — gains kv = 1, kω = 0.5,
// T0 = 0.04, the sampled law; what `cotrack fleet --robots N` runs. A large run writes a JSON
// summary and the robots asked for (--record), never every robot.
//
// --floor runs, instead of the engine, the machine's floor for the same work: the same
// arrays (poses, e^{iθ}, broadcasts, feedback, CSR), the same threads and partition and
// barriers, streaming over every in-edge and evaluating exactly as many sin/cos as the
// engine does per robot and interval, with the engine's kernels — one cos/sin of the
// heading (sincos_batch, in blocks of 64) and the 1 + ⌊(n − 2)/2⌋ small rotations of the
// n-point Lobatto quadrature (expi_taylor, vectorised) — and nothing else.

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/generated_fleet.hpp"
#include "cotrack/sim/sincos_batch.hpp"
#include "sim/reference_solution.hpp"

using namespace cotrack;

namespace {

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

LeaderReference paper_leader() {
  return LeaderReference({0.0, -6.25, 0.0}, Expression::of_time("4 + 1/sqrt(100*t + 200)", {"bench", 0, "v"}),
                         Expression::of_time("0.8 - 1/sqrt(400*t + 800)", {"bench", 0, "omega"}));
}

template <class T>
void write_raw(const std::string& path, const std::vector<T>& v) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

void dump_poses(const std::string& path, std::span<const Pose> poses) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(poses.data()), static_cast<std::streamsize>(poses.size() * sizeof(Pose)));
}

/// The floor: see the header comment.
double run_floor(std::vector<Pose>& pose, const InAdjacency& g, int periods, int m, int threads) {
  const int n = g.num_robots, small = 1 + (m - 2) / 2;  // the engine's small rotations per robot
  const std::size_t size = pose.size();
  std::vector<UnitComplex> heading(size);
  std::vector<RobotBroadcast> sent(size);
  std::vector<ConsensusFeedback> fb(size);
  for (std::size_t i = 0; i < size; ++i) sent[i] = {pose[i].theta, pose[i].x};
  std::barrier<> barrier(threads);
  auto body = [&](int t) {
    const int begin = 1 + static_cast<int>(static_cast<long long>(n) * t / threads);
    const int end = 1 + static_cast<int>(static_cast<long long>(n) * (t + 1) / threads);
    constexpr int kBlock = 64;
    alignas(64) double th[kBlock], c[kBlock], s[kBlock], a[kBlock];
    for (int k = 0; k < periods; ++k) {
      for (int i = begin; i < end; ++i) {  // latch phase: every in-edge's broadcast read
        double sa = 0, sb = 0;
        for (std::uint32_t e = g.row_start[i - 1]; e < g.row_start[i]; ++e) {
          const RobotBroadcast& q = sent[static_cast<std::size_t>(g.source[e])];
          sa += g.weight[e] * q.theta;
          sb += q.x_tilde;
        }
        fb[static_cast<std::size_t>(i)] = {sb, sa};
      }
      if (threads > 1) barrier.arrive_and_wait();
      for (int i0 = begin; i0 < end; i0 += kBlock) {  // update phase: the engine's kernels
        const int nb = std::min(end - i0, kBlock);
        for (int r = 0; r < nb; ++r) {
          // arguments of the engine's sizes: headings that advance like the fleet's
          // (ω0·T0), small angles of the size Δω·T0
          Pose& p = pose[static_cast<std::size_t>(i0 + r)];
          th[r] = p.theta += 1e-9 * fb[static_cast<std::size_t>(i0 + r)].dv + 0.032;
          a[r] = 1e-3 + 1e-12 * fb[static_cast<std::size_t>(i0 + r)].domega;
        }
        sincos_batch(th, c, s, static_cast<std::size_t>(nb));  // one cos/sin per robot
#pragma omp simd
        for (int r = 0; r < nb; ++r) {  // and the small rotations, vectorised as in the engine
          UnitComplex z{c[r], s[r]};
          for (int q = 0; q < small; ++q) z = z * expi_taylor(a[r] * (q + 1));
          c[r] = z.re, s[r] = z.im;
        }
        for (int r = 0; r < nb; ++r) {
          const auto u = static_cast<std::size_t>(i0 + r);
          heading[u] = {c[r], s[r]};
          sent[u] = {pose[u].theta, c[r]};
        }
      }
      if (threads > 1) barrier.arrive_and_wait();
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  {
    std::vector<std::jthread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(body, t);
    body(0);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int paper_accuracy(int m) {
  nlohmann::ordered_json j;
  for (Law law : {Law::sampled, Law::continuous}) {
    Scenario s = load_scenario_text(embedded::kPaperScenario, "<embedded paper scenario>");
    s.controller.law = law;
    s.simulation.t_final_s = 20.0;
    s.simulation.output_period_s = 20.0;
    const std::vector<Pose> ref = testing::reference_poses_at(s, 20.0L);
    auto worst = [&](const std::vector<Pose>& p) {
      double w = 0;
      for (std::size_t i = 0; i < ref.size(); ++i)
        w = std::max({w, std::abs(p[i].x - ref[i].x), std::abs(p[i].y - ref[i].y), std::abs(p[i].theta - ref[i].theta)});
      return w;
    };
    const std::string name = law_name(law);
    j[name]["core"] = worst(simulate_poses_at(s, 20.0));
    std::vector<Pose> ref_shifted(ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i)
      ref_shifted[i] = i == 0 ? ref[i] : shift_by_offset(ref[i], s.robots[i - 1].offset);
    dump_poses("paper_" + name + "_reference_t20.f64", ref_shifted);  // for the peers (shifted poses)
    if (law == Law::sampled) {
      FleetEngine e = FleetEngine::from_scenario(s, {1, m});
      e.run();
      std::vector<Pose> p;
      for (int i = 0; i <= e.num_robots(); ++i) p.push_back(e.world_pose(i));
      j[name]["engine"] = worst(p);
      dump_poses("paper_sampled_cotrack_t20.f64", e.shifted_poses());
    }
  }
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cotrack large-fleet driver (scripts/bench)"};
  int n = 1000, periods = 1000, threads = 1, m = 5;
  std::vector<int> dump_at;
  std::vector<std::string> dump_file;
  std::uint64_t seed = 1;
  bool floor = false, paper = false;
  std::string record, record_out = "record.csv", summary, dump_setup;
  app.add_option("--robots", n);
  app.add_option("--periods", periods);
  app.add_option("--seed", seed);
  app.add_option("--threads", threads);
  app.add_option("--nodes", m);
  app.add_option("--record", record, "Robots to record, e.g. 0,1,2");
  app.add_option("--record-out", record_out);
  app.add_option("--summary", summary);
  app.add_option("--dump-setup", dump_setup);
  app.add_option("--dump-at", dump_at, "Samples at which to dump every pose (repeatable, pairs with --dump-file)");
  app.add_option("--dump-file", dump_file);
  app.add_flag("--floor", floor);
  app.add_flag("--paper", paper);
  CLI11_PARSE(app, argc, argv);
  if (paper) return paper_accuracy(m);

  const double rss0 = peak_rss_bytes();
  GeneratedFleet fleet = generate_fleet({0.0, -6.25, 0.0}, n, 2.0, parse_graph_family("random:3", {"bench", 0, "graph"}), seed);
  InAdjacency graph = std::move(fleet.graph);
  const std::size_t edges = graph.num_edges();
  std::vector<Pose> init = std::move(fleet.initial);
  if (!dump_setup.empty()) {
    write_raw(dump_setup + ".init.f64", init);
    write_raw(dump_setup + ".rows.u32", graph.row_start);
    write_raw(dump_setup + ".src.i32", graph.source);
    write_raw(dump_setup + ".w.f64", graph.weight);
  }
  nlohmann::ordered_json j;
  j["robots"] = n, j["edges"] = edges, j["periods"] = periods, j["threads"] = threads, j["nodes"] = m;
  j["seed"] = seed;
  const double T0 = 0.04;
  if (floor) {
    std::vector<Pose> pose(static_cast<std::size_t>(n) + 1);
    std::copy(init.begin(), init.end(), pose.begin() + 1);
    init = {};
    j["mode"] = "floor";
    j["wall_s"] = run_floor(pose, graph, periods, m, threads);
  } else {
    j["mode"] = "engine";
    const auto t0 = std::chrono::steady_clock::now();
    auto track = std::make_shared<LeaderTrack>(paper_leader(), T0, periods * T0, m);
    FleetEngine engine(track, Law::sampled, {1.0, 0.5}, std::move(graph), std::move(init), {}, {threads, m});
    std::vector<int> rec;
    for (std::string_view s(record); !s.empty();) {
      const auto c = s.find(',');
      rec.push_back(std::stoi(std::string(s.substr(0, c))));
      s = c == std::string_view::npos ? std::string_view() : s.substr(c + 1);
    }
    std::FILE* rf = rec.empty() ? nullptr : std::fopen(record_out.c_str(), "w");
    if (rf) std::fputs("t,robot,x,y,theta\n", rf);
    double final_max_error = 0;
    const auto K = static_cast<std::size_t>(periods);
    engine.run([&](const FleetEngine& e, std::size_t k) {
      if (rf)
        for (int i : rec)
          if (i >= 0 && i <= e.num_robots()) {
            const Pose p = e.world_pose(i);
            std::fprintf(rf, "%.17g,%d,%.17g,%.17g,%.17g\n", e.time(), i, p.x, p.y, p.theta);
          }
      for (std::size_t d = 0; d < dump_at.size() && d < dump_file.size(); ++d)
        if (k == static_cast<std::size_t>(dump_at[d])) dump_poses(dump_file[d], e.shifted_poses());
      if (k == K) {
        const Pose& l = e.shifted_pose(0);
        for (int i = 1; i <= e.num_robots(); ++i) {
          const Pose& p = e.shifted_pose(i);
          final_max_error = std::max(final_max_error, std::hypot(p.x - l.x, p.y - l.y, p.theta - l.theta));
        }
      }
    });
    if (rf) std::fclose(rf);
    j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    j["engine_bytes"] = engine.memory_bytes();
    j["final_max_error"] = final_max_error;
    j["diverged"] = engine.diverged();
  }
  j["peak_rss_bytes"] = peak_rss_bytes();
  j["baseline_rss_bytes"] = rss0;
  j["ns_per_robot_interval"] = j["wall_s"].get<double>() * 1e9 / n / periods;
  if (!summary.empty()) std::ofstream(summary) << j.dump(2) << '\n';
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
