#include "cotrack/study/sweep.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <charconv>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

#include "cotrack/analysis/convergence.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/analysis/spacing.hpp"
#include "cotrack/csv.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/generated_fleet.hpp"
#include "cotrack/sim/run.hpp"

namespace cotrack {

namespace {

std::optional<double> parse_double(const std::string& s) {
  double v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) out.push_back(cur), cur.clear();
    else cur += c;
  }
  out.push_back(cur);
  return out;
}


/// A swept value as the text of its --set (17 digits: it reads back as the same double).
std::string set_value(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

// ---- parsing -----------------------------------------------------------------------

std::vector<double> SweepParam::values() const {
  if (log) return analysis::log_spaced(from, to, count);
  std::vector<double> v(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    // (B − A)·j first, then / (N − 1): a grid of whole numbers (seed=1:50:50) stays whole.
    const double step = count == 1 ? 0.0 : (to - from) * static_cast<double>(j) / (count - 1);
    v[static_cast<std::size_t>(j)] = j == count - 1 && count > 1 ? to : from + step;  // ends exact
  }
  return v;
}

SweepParam parse_sweep_param(const std::string& text) {
  const SourceLocation at{"--param", 0, "--param"};
  const auto eq = text.find('=');
  const std::string expected = "expected KEY=A:B:N or KEY=A:B:N:log, got \"" + text + "\"";
  if (eq == std::string::npos || eq == 0) throw InputError(at, expected);
  SweepParam p;
  p.key = text.substr(0, eq);
  const std::vector<std::string> f = split(text.substr(eq + 1), ':');
  if (f.size() != 3 && f.size() != 4) throw InputError(at, expected);
  if (f.size() == 4) {
    if (f[3] != "log") throw InputError(at, expected);
    p.log = true;
  }
  const auto a = parse_double(f[0]), b = parse_double(f[1]);
  int n = 0;
  const auto [ptr, ec] = std::from_chars(f[2].data(), f[2].data() + f[2].size(), n);
  if (!a || !b || ec != std::errc() || ptr != f[2].data() + f[2].size() || n < 1)
    throw InputError(at, expected + " (A, B numbers, N an integer >= 1)");
  if (p.log && !(*a > 0 && *b > 0)) throw InputError(at, "a log range needs A > 0 and B > 0, got \"" + text + "\"");
  p.from = *a, p.to = *b, p.count = n;
  return p;
}

double parse_initial_spec(const std::string& text) {
  const SourceLocation at{"--initial", 0, "--initial"};
  if (text.rfind("random:", 0) != 0) throw InputError(at, "expected random:R, got \"" + text + "\"");
  const auto r = parse_double(text.substr(7));
  if (!r || *r < 0) throw InputError(at, "expected random:R with a radius R >= 0, got \"" + text + "\"");
  return *r;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const SourceLocation at{"--shard", 0, "--shard"};
  const std::vector<std::string> f = split(text, '/');
  int i = -1, m = 0;
  if (f.size() == 2) {
    const auto [p1, e1] = std::from_chars(f[0].data(), f[0].data() + f[0].size(), i);
    const auto [p2, e2] = std::from_chars(f[1].data(), f[1].data() + f[1].size(), m);
    if (e1 == std::errc() && e2 == std::errc() && p1 == f[0].data() + f[0].size() &&
        p2 == f[1].data() + f[1].size() && m >= 1 && i >= 0 && i < m)
      return {i, m};
  }
  throw InputError(at, "expected I/M with 0 <= I < M, got \"" + text + "\"");
}

// ---- the study ---------------------------------------------------------------------

struct Sweep::Point {
  Scenario scenario;
  std::vector<std::string> overrides;      // the grid point's --param values
  InAdjacency graph;                       // the scenario's own graph
  std::shared_ptr<const LeaderTrack> track;  // null for the continuous law
};

namespace {
std::atomic<std::uint64_t> next_sweep_id{1};
}  // namespace

Sweep::Sweep(SweepSpec spec) : spec_(std::move(spec)), id_(next_sweep_id.fetch_add(1)) {
  if (!spec_.load) throw std::invalid_argument("Sweep: no scenario loader");
  if (spec_.runs < 1) throw InputError({"--runs", 0, "--runs"}, "expected at least one run");
  if (spec_.threads < 1) throw InputError({"--threads", 0, "--threads"}, "expected at least one thread");
  for (const SweepParam& p : spec_.params) grid_size_ *= static_cast<std::size_t>(p.count);
  // Grid point g: the first parameter varies slowest.
  for (std::size_t g = 0; g < grid_size_; ++g) {
    std::vector<double> values(spec_.params.size());
    std::vector<std::string> overrides;
    std::size_t rest = g;
    for (std::size_t q = spec_.params.size(); q-- > 0;) {
      const auto c = static_cast<std::size_t>(spec_.params[q].count);
      values[q] = spec_.params[q].values()[rest % c];
      rest /= c;
    }
    for (std::size_t q = 0; q < values.size(); ++q)
      overrides.push_back(spec_.params[q].key + "=" + set_value(values[q]));
    auto pt = std::make_shared<Point>(Point{[&] {
      try {
        return spec_.load(overrides);
      } catch (const InputError& e) {
        if (e.where().file != "--set") throw;
        throw InputError({"--param", 0, e.where().key}, e.message());
      }
    }(), overrides, {}, nullptr});
    pt->graph = InAdjacency::from_digraph(pt->scenario.graph);
    if (spec_.graph && spec_.graph->kind != GraphKind::random)  // the same for every run; fails now if a file does not fit
      pt->graph = make_graph(*spec_.graph, pt->scenario.num_robots(), 0);
    if (pt->scenario.controller.law != Law::continuous && !fleet_engine_refusal(pt->scenario))
      pt->track = std::make_shared<LeaderTrack>(pt->scenario.leader, pt->scenario.controller.period_s,
                                                pt->scenario.simulation.t_final_s,
                                                spec_.engine.quadrature_nodes);
    grid_values_.push_back(std::move(values));
    points_.push_back(std::move(pt));
  }
}

const Sweep::Point& Sweep::point(std::size_t g) const { return *points_[g]; }

std::string Sweep::header() const {
  std::string h = "run,seed";
  for (const SweepParam& p : spec_.params) h += "," + p.key;
  return h + ",final_error,settling_time,decay_rate,diverged,threshold";
}

SweepRunResult Sweep::run_one(std::size_t r) const {
  const std::size_t g = r / spec_.runs;
  const Point& pt = point(g);
  const Scenario& s = pt.scenario;
  SweepRunResult out;
  out.run = r;
  out.seed = derive_seed(spec_.seed, r);
  out.values = grid_values_[g];

  // This run's initial world poses and graph.
  std::vector<Pose> world(s.robots.size());
  SplitMix64 rng(out.seed);
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    world[i] = spec_.initial_radius ? random_pose_around(s.robots[i].initial_pose, *spec_.initial_radius, rng)
                                    : s.robots[i].initial_pose;
  }
  InAdjacency graph = spec_.graph && spec_.graph->kind == GraphKind::random
                          ? make_graph(*spec_.graph, s.num_robots(), derive_seed(out.seed, 1))
                          : pt.graph;

  // This run's draws of the channel and the sensor (delay, loss, noise, clocks, schedule).
  const std::uint64_t draws_seed = derive_seed(out.seed, 2);
  // One run through the run contract (sim/run.hpp). The engine is the study's, as it has
  // always been: the fleet engine for every run it can take (delay, loss and noise
  // included), measured at its sampling instants, its leader's track shared by the grid
  // point's runs; the general simulator, at the output times, for the continuous law and
  // what the fleet engine refuses.
  const bool fleet = pt.track != nullptr;
  // This run's scenario: the grid point's, with the run's initial poses, graph and seed. Each
  // worker thread keeps one copy per grid point and overwrites those three fields every run
  // (a copy re-parses the leader's expressions, which would cost more than a short run).
  thread_local struct {
    std::uint64_t sweep = 0;
    std::size_t point = 0;
    std::optional<Scenario> scenario;
  } cached;
  std::optional<Scenario> own;
  if (!s.imperfections.clocks.ideal()) {
    // Clock phases and drifts are drawn when a scenario loads, from its seed: load this
    // run's copy with the run's seed, so every run draws its own clocks.
    std::vector<std::string> ov = pt.overrides;
    ov.push_back("seed=" + std::to_string(draws_seed));
    own.emplace(spec_.load(ov));
  } else if (cached.sweep != id_ || cached.point != g || !cached.scenario) {
    cached.scenario.emplace(s);
    cached.sweep = id_, cached.point = g;
  }
  Scenario& copy = own ? *own : *cached.scenario;
  for (std::size_t i = 0; i < world.size(); ++i) copy.robots[i].initial_pose = world[i];
  copy.graph = graph.to_digraph();
  copy.seed = draws_seed;
  RunOptions options;
  options.engine = fleet ? Engine::fleet : Engine::general;
  options.outputs_at_samples = fleet;
  options.leader_track = pt.track;
  options.threads = 1;  // threads go over runs
  out.threshold = convergence_threshold(copy);
  RunMetrics metrics(RunMetricsOptions{.settle_threshold = out.threshold,
                                       .horizon_s = last_output_time(copy, options.outputs_at_samples)});
  const RunStream result = stream_run(copy, [&](const Sample& x) { metrics.add(x.t, x.shifted_poses); }, options);
  out.diverged = result.outcome.diverged;
  const RunSummary sum = metrics.summary();
  out.final_error = out.diverged ? std::nan("") : sum.final_max_error;
  if (!out.diverged) out.settling_time = sum.settling_time_s, out.decay_rate = sum.decay_rate_per_s;
  return out;
}

std::string Sweep::format_row(const SweepRunResult& x) const {
  // The numbers as every CSV writes them (io/csv.hpp); a diverged run's final error is nan.
  std::string row;
  append_csv_field(row, x.run), row += ',', append_csv_field(row, x.seed);
  for (double v : x.values) row += ',', append_csv_field(row, v);
  row += ',', append_csv_field(row, std::isfinite(x.final_error) ? x.final_error : std::nan(""));
  row += ',', append_csv_field(row, x.settling_time);
  row += ',', append_csv_field(row, x.decay_rate);
  row += ',', append_csv_field(row, x.diverged);
  row += ',', append_csv_field(row, x.threshold);
  return row;
}

std::size_t Sweep::shard_runs() const {
  const std::size_t total = total_runs();
  const auto shard = static_cast<std::size_t>(spec_.shard), shards = static_cast<std::size_t>(spec_.shards);
  return total > shard ? (total - shard + shards - 1) / shards : 0;
}

void Sweep::for_each_result(std::size_t first, const std::function<void(const SweepRunResult&)>& consume) const {
  const auto shard = static_cast<std::size_t>(spec_.shard), shards = static_cast<std::size_t>(spec_.shards);
  auto run_of = [&](std::size_t q) { return shard + q * shards; };
  // Workers take runs in order; the caller's thread consumes each result once every earlier
  // one is done.
  const std::size_t todo = shard_runs() > first ? shard_runs() - first : 0;
  std::vector<std::optional<SweepRunResult>> results(todo);
  std::mutex mu;
  std::condition_variable cv;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t q = next.fetch_add(1);
      if (q >= todo || stop) return;
      std::optional<SweepRunResult> result;
      try {
        result = run_one(run_of(first + q));
      } catch (...) {
        std::lock_guard lock(mu);
        if (!failure) failure = std::current_exception();
        stop = true;
        cv.notify_all();
        return;
      }
      std::lock_guard lock(mu);
      results[q] = std::move(result);
      cv.notify_all();
    }
  };
  const int nthreads = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(std::max(spec_.threads, 1)), std::max<std::size_t>(todo, 1)));
  std::vector<std::jthread> pool;
  for (int t = 0; t < nthreads; ++t) pool.emplace_back(worker);
  try {
    for (std::size_t q = 0; q < todo; ++q) {
      std::unique_lock lock(mu);
      cv.wait(lock, [&] { return results[q].has_value() || stop.load(); });
      if (!results[q]) break;
      const SweepRunResult result = std::move(*results[q]);
      results[q].reset();
      lock.unlock();
      consume(result);
    }
  } catch (...) {
    stop = true;  // the workers finish the run they are in, then return
    pool.clear();
    throw;
  }
  stop = true;
  pool.clear();
  if (failure) std::rethrow_exception(failure);
}

std::vector<SweepRunResult> Sweep::results(const std::function<void(std::size_t, std::size_t)>& progress) const {
  std::vector<SweepRunResult> out;
  out.reserve(shard_runs());
  for_each_result(0, [&](const SweepRunResult& r) {
    out.push_back(r);
    if (progress) progress(out.size(), shard_runs());
  });
  return out;
}

SweepReport Sweep::run(const std::string& csv_path, bool resume,
                       const std::function<void(std::size_t, std::size_t)>& progress) const {
  SweepReport rep;
  rep.total_runs = total_runs();
  const auto shard = static_cast<std::size_t>(spec_.shard), shards = static_cast<std::size_t>(spec_.shards);
  rep.shard_runs = shard_runs();
  const std::string head = header();

  // Resume: keep the complete rows, in order, that this study would have written.
  std::size_t done = 0;
  std::uintmax_t keep_bytes = 0;
  const bool exists = std::filesystem::exists(csv_path);
  if (resume && exists) {
    if (!std::filesystem::is_regular_file(csv_path))
      throw InputError({csv_path, 0, "--resume"}, "cannot resume: the output is not a regular file");
    std::ifstream in(csv_path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const ResumePoint at = resume_point(text.str(), csv_path, head, rep.shard_runs, shard, shards);
    done = at.done;
    keep_bytes = at.keep_bytes;
  }
  rep.already_done = done;
  if (resume && exists && keep_bytes > 0) {
    std::filesystem::resize_file(csv_path, keep_bytes);
  } else {
    std::ofstream(csv_path, std::ios::binary | std::ios::trunc) << head << '\n';
  }
  std::FILE* out = std::fopen(csv_path.c_str(), "ab");
  if (!out) throw InputError({csv_path, 0, "--out"}, std::string("cannot write the output file: ") + std::strerror(errno));
  int write_error = 0;

  // A failed write (a full disk, a file size limit) stops the study: the file keeps its
  // complete rows (a cut last line is dropped by --resume), and the error names it.
  struct WriteFailed {};
  try {
    for_each_result(done, [&](const SweepRunResult& result) {
      const std::string row = format_row(result);
      if (std::fputs(row.c_str(), out) < 0 || std::fputc('\n', out) == EOF || std::fflush(out) != 0) {
        write_error = errno;
        throw WriteFailed{};
      }
      ++rep.written;
      if (progress) progress(done + rep.written, rep.shard_runs);
    });
  } catch (const WriteFailed&) {
  } catch (...) {
    std::fclose(out);
    throw;
  }
  if (std::fclose(out) != 0 && !write_error) write_error = errno;
  if (write_error)
    throw InputError({csv_path, 0, "--out"},
                     std::string("write failed: ") + std::strerror(write_error) + " after " +
                         std::to_string(done + rep.written) + " complete rows; --resume continues from them");
  return rep;
}

}  // namespace cotrack
