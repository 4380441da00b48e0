// cotrack._core: the library as Python sees it (pybind11). The Python layer
// (python/cotrack/api.py) gives it its documented shape; this file only converts.
//
// Every run, analysis and sweep goes through the library functions the command line calls
// (cotrack/use/requests.hpp for what a request refuses and its backstops and what a study
// loads, run_adapter.hpp for the run itself, cotrack/use/run_report.hpp for errors and
// summary.json, cotrack/io/analysis_json.hpp, cotrack/study/period_sweep.hpp,
// cotrack/study/sweep.hpp), so its numbers are the CLI's bits.
//
// The GIL is released while C++ works. Long work reports progress through
// PythonProgress, which at most every 20 ms takes the GIL back, lets Python handle a pending
// signal (Ctrl-C raises KeyboardInterrupt there) and calls the user's callback; an exception
// there stops the run by unwinding it (the library's progress callbacks may throw), and is
// raised in Python once the GIL is held again.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <malloc.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/analysis/sampling_limit.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/embedded_scenarios.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/analysis_json.hpp"
#include "cotrack/io/body_report.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/study/period_sweep.hpp"
#include "cotrack/study/sweep.hpp"
#include "cotrack/use/fleet_run.hpp"
#include "cotrack/use/requests.hpp"
#include "cotrack/use/run_report.hpp"
#include "run_adapter.hpp"

namespace py = pybind11;

namespace cotrack::python {
namespace {

/// A loaded scenario as Python holds it. Its leader's expressions must not be evaluated by two
/// threads at once (muparser keeps a scratch stack: leader/expression.hpp), and Python
/// threads may run the same Scenario in parallel: a call leases it (ScenarioLease).
struct CoreScenario {
  explicit CoreScenario(Scenario s) : scenario(std::move(s)) {}
  Scenario scenario;
  std::atomic<bool> busy{false};
};

/// The scenario for one call: the object itself when no other call is using it, else a copy
/// made for this call (a copy re-parses the expressions' text, which nothing changes, so it
/// may be made while another thread runs the original).
class ScenarioLease {
 public:
  explicit ScenarioLease(CoreScenario& c) : core_(c), mine_(!c.busy.exchange(true)) {
    if (!mine_) copy_.emplace(c.scenario);
  }
  ~ScenarioLease() {
    if (mine_) core_.busy = false;
  }
  ScenarioLease(const ScenarioLease&) = delete;
  ScenarioLease& operator=(const ScenarioLease&) = delete;
  const Scenario& get() const { return mine_ ? core_.scenario : *copy_; }

 private:
  CoreScenario& core_;
  bool mine_;
  std::optional<Scenario> copy_;
};

/// A lease made without the GIL (a copy re-parses the expressions).
std::optional<ScenarioLease> release_and_lease(CoreScenario& c) {
  py::gil_scoped_release nogil;
  return std::optional<ScenarioLease>(std::in_place, c);
}

/// Thrown through C++ frames when Python raised (the error indicator is set).
struct PythonRaised {};

/// The progress callback of a run: see the file's comment. Called without the GIL.
class PythonProgress {
 public:
  explicit PythonProgress(const py::object& callback) : callback_(callback) {}
  void operator()(double fraction) {
    // The clock is read at every 8th report only (a run reports at every output: reading it
    // each time would cost 2500 clock reads in the paper's 5 ms run).
    if (started_ && ++calls_ % 8 != 0 && fraction < 1.0) return;
    const auto now = std::chrono::steady_clock::now();
    if (started_ && now - last_ < std::chrono::milliseconds(20) && fraction < 1.0) return;
    started_ = true;
    last_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw PythonRaised{};
    if (!callback_.is_none()) {
      try {
        callback_(fraction);
      } catch (py::error_already_set& e) {
        e.restore();
        throw PythonRaised{};
      }
    }
  }

 private:
  const py::object& callback_;
  bool started_ = false;
  unsigned calls_ = 0;
  std::chrono::steady_clock::time_point last_;
};

const char* engine_name_of(Engine e) { return cotrack::engine_name(e); }

/// An allocator that leaves the doubles a resize() adds uninitialised: the observer writes
/// every one of them next (zeroing 1 MB first costs the paper's run 0.05 ms).
template <typename T>
struct UninitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  UninitAllocator() = default;
  template <typename U>
  UninitAllocator(const UninitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
using Buffer = std::vector<double, UninitAllocator<double>>;

/// `n` more elements at the end of `v` (its reserve makes this cheap); where they start.
double* grow(Buffer& v, std::size_t n) {
  v.resize(v.size() + n);
  return v.data() + v.size() - n;
}

/// A numpy array that owns `data` (no copy), of `shape`.
template <typename V>
py::array_t<typename V::value_type> owned(V&& data, std::vector<py::ssize_t> shape) {
  auto* heap = new V(std::move(data));
  py::capsule free(heap, [](void* p) { delete static_cast<V*>(p); });
  return py::array_t<typename V::value_type>(shape, heap->data(), free);
}

std::shared_ptr<CoreScenario> load(const std::string& text, const std::string& source,
                                   const std::vector<std::string>& overrides, bool require_spanning_tree) {
  LoadOptions options;
  options.require_spanning_tree = require_spanning_tree;
  py::gil_scoped_release nogil;
  return std::make_shared<CoreScenario>(load_scenario_text(text, source, overrides, options));
}

py::dict simulate(const std::shared_ptr<CoreScenario>& ptr, bool lyapunov, const std::string& engine_name,
                  const py::object& progress) {
  const std::optional<ScenarioLease> lease = release_and_lease(*ptr);
  const Scenario& s = lease->get();
  const std::optional<Engine> engine = parse_engine(engine_name);
  if (!engine) throw py::value_error("engine='" + engine_name + "': expected 'auto', 'general' or 'fleet'");
  const std::size_t nodes = s.robots.size() + 1, followers = s.robots.size();
  const bool drives = s.any_drive();
  std::vector<double> t;
  Buffer poses, inputs, commanded, errors, bars;
  std::vector<analysis::LyapunovRow> rows;
  std::vector<std::string> notes;
  std::optional<RunReport> report;
  RunStream run;
  std::string summary;
  bool raised = false;
  PythonProgress tick(progress);
  {
    py::gil_scoped_release nogil;
    const RunBackstops backstops = check_run_request(s, lyapunov, /*force=*/false, *engine);
    if (!backstops.note.empty()) notes.push_back(backstops.note);
    const auto outputs = static_cast<std::size_t>(std::min(backstops.cost.outputs, 1e7));
    t.reserve(outputs);
    poses.reserve(outputs * nodes * 3);
    inputs.reserve(outputs * nodes * 2);
    if (drives) commanded.reserve(outputs * nodes * 2);
    errors.reserve(outputs * followers * 3);
    bars.reserve(outputs * followers * 3);
    report.emplace(s, lyapunov);
    if (report->demand()) notes.push_back(leader_demand_warning(*report->demand()));
    if (lyapunov && !report->lyapunov_available())
      notes.push_back("lyapunov: not available: " + report->lyapunov_reason());
    // Each output appends its rows in place (no temporaries): the arrays of trajectory.csv,
    // errors.csv and lyapunov.csv, row-major, leader first.
    auto observe = [&](const Sample& x) {
      t.push_back(x.t);
      double* p = grow(poses, nodes * 3);
      double* u = grow(inputs, nodes * 2);
      for (std::size_t i = 0; i < nodes; ++i) {
        p[3 * i] = x.poses[i].x, p[3 * i + 1] = x.poses[i].y, p[3 * i + 2] = x.poses[i].theta;
        u[2 * i] = x.inputs[i].v, u[2 * i + 1] = x.inputs[i].omega;
      }
      if (drives) {  // without a drive the commands are the inputs (Sample::commanded)
        double* c = grow(commanded, nodes * 2);
        for (std::size_t i = 0; i < nodes; ++i) c[2 * i] = x.commanded[i].v, c[2 * i + 1] = x.commanded[i].omega;
      }
      double* e = grow(errors, followers * 3);
      double* b = grow(bars, followers * 3);
      for (std::size_t i = 1; i < nodes; ++i) {
        const FollowerErrors f = errors_at(x, i);
        double* ei = e + 3 * (i - 1);
        double* bi = b + 3 * (i - 1);
        ei[0] = f.error.ex, ei[1] = f.error.ey, ei[2] = f.error.etheta;
        bi[0] = f.bar.xbar, bi[1] = f.bar.ybar, bi[2] = f.bar.thetabar;
      }
      if (const std::optional<analysis::LyapunovRow> r = report->add(x)) rows.push_back(*r);
    };
    try {
      run = run_scenario(s, observe, backstops, std::ref(tick));
      summary = report->summary(run).dump();
      if (run.engine.engine == Engine::fleet)
        if (const std::string note = fleet_turn_note(run.fleet_max_turn_rad); !note.empty()) notes.push_back(note);
    } catch (const PythonRaised&) {
      raised = true;
    }
  }
  if (raised) throw py::error_already_set();
  const auto n = static_cast<py::ssize_t>(t.size());
  const auto N1 = static_cast<py::ssize_t>(nodes), N = static_cast<py::ssize_t>(followers);
  py::dict out;
  out["t"] = owned(std::move(t), {n});
  out["poses"] = owned(std::move(poses), {n, N1, 3});
  out["inputs"] = owned(std::move(inputs), {n, N1, 2});
  out["commanded"] = drives ? py::object(owned(std::move(commanded), {n, N1, 2})) : py::object(out["inputs"]);
  out["errors"] = owned(std::move(errors), {n, N, 3});
  out["bar_errors"] = owned(std::move(bars), {n, N, 3});
  out["summary"] = py::module_::import("json").attr("loads")(summary);
  out["engine"] = std::string(engine_name_of(run.engine.engine));
  out["engine_why"] = run.engine.why;
  out["diverged"] = run.outcome.diverged;
  out["diverged_at_s"] = run.outcome.diverged_at_s;
  out["notes"] = notes;
  if (lyapunov && report->lyapunov_available()) {
    const auto m = static_cast<py::ssize_t>(rows.size());
    std::vector<double> cols[8];
    for (auto& c : cols) c.reserve(rows.size());
    for (const analysis::LyapunovRow& r : rows) {
      const double v[8] = {r.t, r.V0, r.V1, r.W1, r.W3, r.Omega, r.norm, r.kexp_bound};
      for (int k = 0; k < 8; ++k) cols[k].push_back(v[k]);
    }
    const char* names[8] = {"t", "V0", "V1", "W1", "W3", "Omega", "norm", "kexp_bound"};
    py::dict l;
    for (int k = 0; k < 8; ++k) l[names[k]] = owned(std::move(cols[k]), {m});
    out["lyapunov"] = l;
  } else {
    out["lyapunov"] = py::none();
  }
  return out;
}

py::dict analyze(const std::shared_ptr<CoreScenario>& ptr, bool empirical, const std::string& sweep_period,
                 const py::object& progress) {
  const std::optional<ScenarioLease> lease = release_and_lease(*ptr);
  const Scenario& s = lease->get();
  std::string report;
  std::vector<double> period, final_error, max_error;
  std::vector<bool> converged;
  bool raised = false;
  PythonProgress tick(progress);
  {
    py::gil_scoped_release nogil;
    check_analyze_request(s, /*force=*/false);
    if (!sweep_period.empty()) check_period_sweep(sweep_period, /*force=*/false);
    try {
      analysis::AnalyzeOptions options;
      options.empirical_limit = empirical;
      tick(0.0);
      report = analysis_json(s, analysis::analyze_scenario(s, options)).dump();
      if (!sweep_period.empty()) {
        // What `cotrack analyze --sweep-period` runs (cotrack/study/period_sweep.hpp).
        const auto [lo, hi, n] = parse_period_sweep(sweep_period);
        for (const analysis::PeriodTrial& trial :
             sweep_periods(s, lo, hi, n, [&](std::size_t done, std::size_t total) {
               tick(static_cast<double>(done) / static_cast<double>(total));
             })) {
          period.push_back(trial.period_s);
          final_error.push_back(trial.final_error);
          max_error.push_back(trial.max_error);
          converged.push_back(trial.converged);
        }
      }
    } catch (const PythonRaised&) {
      raised = true;
    }
  }
  if (raised) throw py::error_already_set();
  py::dict out;
  out["report"] = py::module_::import("json").attr("loads")(report);
  if (!sweep_period.empty()) {
    py::dict sweep;
    sweep["period"] = owned(std::move(period), {static_cast<py::ssize_t>(period.size())});
    const auto m = static_cast<py::ssize_t>(final_error.size());
    sweep["final_error"] = owned(std::move(final_error), {m});
    sweep["max_error"] = owned(std::move(max_error), {m});
    py::array_t<bool> c(m);
    for (py::ssize_t k = 0; k < m; ++k) c.mutable_at(k) = converged[static_cast<std::size_t>(k)];
    sweep["converged"] = c;
    out["sweep_period"] = sweep;
  }
  return out;
}

py::dict sweep(const std::string& text, const std::string& source, const std::vector<std::string>& overrides,
               std::size_t runs, std::uint64_t seed, const std::string& initial, const std::string& graph,
               const std::vector<std::string>& params, int threads, int shard, int shards,
               const py::object& progress) {
  std::vector<SweepRunResult> results;
  std::string header, sweep_note;
  std::vector<std::string> keys;
  bool raised = false;
  PythonProgress tick(progress);
  {
    py::gil_scoped_release nogil;
    SweepSpec spec;
    // What `cotrack sweep` loads for each grid point (cotrack/use/requests.hpp: study_loader).
    spec.load = study_loader(
        [text, source](const std::vector<std::string>& all) { return load_scenario_text(text, source, all); },
        overrides);
    spec.runs = runs;
    spec.seed = seed;
    if (!initial.empty()) spec.initial_radius = parse_initial_spec(initial);
    if (!graph.empty()) spec.graph = parse_graph_family(graph, {"--graph", 0, "--graph"});
    for (const std::string& p : params) spec.params.push_back(parse_sweep_param(p));
    for (const SweepParam& p : spec.params) keys.push_back(p.key);
    spec.threads = std::max(threads, 1);
    // shard=(I, M) as `--shard I/M`, with its checks and message
    std::tie(spec.shard, spec.shards) = parse_shard(std::to_string(shard) + "/" + std::to_string(shards));
    // What `cotrack sweep` refuses and costs (cotrack/use/requests.hpp); its note is the CLI's.
    sweep_note = check_sweep_request(spec, "", /*force=*/false).note;
    const Sweep study(std::move(spec));
    header = study.header();
    try {
      results = study.results([&](std::size_t done, std::size_t total) {
        tick(total ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
      });
    } catch (const PythonRaised&) {
      raised = true;
    }
  }
  if (raised) throw py::error_already_set();
  const auto n = static_cast<py::ssize_t>(results.size());
  std::vector<std::uint64_t> run(results.size()), seeds(results.size());
  std::vector<double> values(results.size() * keys.size()), final_error(results.size()),
      settling(results.size()), decay(results.size()), threshold(results.size());
  py::array_t<bool> diverged(n);
  for (std::size_t k = 0; k < results.size(); ++k) {
    const SweepRunResult& r = results[k];
    run[k] = r.run;
    seeds[k] = r.seed;
    for (std::size_t p = 0; p < keys.size(); ++p) values[k * keys.size() + p] = r.values[p];
    final_error[k] = r.final_error;
    settling[k] = r.settling_time.value_or(std::nan(""));
    decay[k] = r.decay_rate.value_or(std::nan(""));
    diverged.mutable_at(static_cast<py::ssize_t>(k)) = r.diverged;
    threshold[k] = r.threshold;
  }
  py::dict out;
  out["header"] = header;
  out["notes"] = sweep_note.empty() ? std::vector<std::string>{} : std::vector<std::string>{sweep_note};
  out["params"] = keys;
  out["run"] = owned(std::move(run), {n});
  out["seed"] = owned(std::move(seeds), {n});
  out["values"] = owned(std::move(values), {n, static_cast<py::ssize_t>(keys.size())});
  out["final_error"] = owned(std::move(final_error), {n});
  out["settling_time"] = owned(std::move(settling), {n});
  out["decay_rate"] = owned(std::move(decay), {n});
  out["diverged"] = diverged;
  out["threshold"] = owned(std::move(threshold), {n});
  return out;
}

py::dict fleet(const std::shared_ptr<CoreScenario>& ptr, std::int64_t robots, const std::string& graph,
               const std::string& initial, std::uint64_t seed, int threads, const std::string& record,
               const py::object& progress) {
  const std::optional<ScenarioLease> lease = release_and_lease(*ptr);
  const Scenario& s = lease->get();
  std::vector<double> t, poses;
  std::vector<int> recorded;
  std::string summary, note, plan_note;
  bool raised = false;
  PythonProgress tick(progress);
  {
    py::gil_scoped_release nogil;
    FleetPlan plan = plan_fleet(s, {.robots = robots, .graph = graph, .initial = initial, .seed = seed,
                                    .threads = threads, .record = record, .force = false});
    plan_note = plan.note;
    recorded = plan.record;
    try {
      const FleetResult result = run_fleet(
          std::move(plan),
          [&](const FleetEngine& e, std::size_t) {
            t.push_back(e.time());
            for (int i : recorded) {
              const Pose p = e.world_pose(i);
              poses.insert(poses.end(), {p.x, p.y, p.theta});
            }
          },
          std::ref(tick));
      summary = result.summary.dump();
      note = result.note;
    } catch (const PythonRaised&) {
      raised = true;
    }
  }
  if (raised) throw py::error_already_set();
  const auto n = static_cast<py::ssize_t>(t.size());
  py::dict out;
  out["t"] = owned(std::move(t), {n});
  out["poses"] = owned(std::move(poses), {n, static_cast<py::ssize_t>(recorded.size()), 3});
  out["recorded"] = recorded;
  out["summary"] = py::module_::import("json").attr("loads")(summary);
  std::vector<std::string> notes;
  if (!plan_note.empty()) notes.push_back(plan_note);
  if (!note.empty()) notes.push_back(note);
  out["notes"] = notes;
  return out;
}

/// For bench/python_simulate.py: what cotrack.simulate does, in C++ alone, without keeping
/// arrays — the request's checks and engine, the run through the run contract, errors.csv's
/// numbers and the report (bench/core_bench.cpp: BM_PaperRunReport). Timed against simulate()
/// in one process, one call after the other, so both see the same load.
double bench_cpp_run(const std::shared_ptr<CoreScenario>& ptr) {
  const std::optional<ScenarioLease> lease = release_and_lease(*ptr);
  const Scenario& s = lease->get();
  py::gil_scoped_release nogil;
  const RunBackstops backstops = check_run_request(s, false, false, Engine::automatic);
  RunReport report(s, false);
  double sum = 0;
  const RunStream run = run_scenario(s, [&](const Sample& x) {
    for (std::size_t i = 1; i < x.poses.size(); ++i) sum += errors_at(x, i).error.ex;
    report.add(x);
  }, backstops, {});
  return sum + static_cast<double>(report.summary(run).dump().size());
}

}  // namespace
}  // namespace cotrack::python

PYBIND11_MODULE(_core, m) {
  using namespace cotrack;
  using namespace cotrack::python;
  // A run's arrays are a few MB, allocated by one call and freed when its Run goes. glibc
  // would hand them back to the kernel at every free and fault them in again at the next run:
  // 290 page faults, 0.35 ms of the paper's 1.6 ms (bench/results.md). Memory up to these
  // thresholds stays with the process instead (set once, when the module is imported).
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  m.doc() = "cotrack's C++ library (pybind11); use the package cotrack, documented in docs/python.md.";

  // InputError: the Python class of cotrack/_errors.py, with the file, line and key.
  static py::object input_error = py::module_::import("cotrack._errors").attr("InputError");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object err = input_error(e.what(), e.where().file, e.where().line, e.where().key, e.message());
      PyErr_SetObject(input_error.ptr(), err.ptr());
    }
  });

  py::class_<CoreScenario, std::shared_ptr<CoreScenario>>(m, "CoreScenario", "A loaded, validated scenario (C++).")
      .def_property_readonly("name", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.name; })
      .def_property_readonly("source", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.source; })
      .def_property_readonly("num_robots", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.num_robots(); })
      .def_property_readonly("robot_ids",
                             [](const CoreScenario& c) {
                               const Scenario& s = c.scenario;
                               std::vector<int> ids{0};
                               for (const RobotSpec& r : s.robots) ids.push_back(r.id);
                               return ids;
                             })
      .def_property_readonly("offsets",
                             [](const CoreScenario& c) {
                               const Scenario& s = c.scenario;
                               std::vector<std::vector<double>> o;
                               for (const RobotSpec& r : s.robots) o.push_back({r.offset.px, r.offset.py});
                               return o;
                             })
      .def_property_readonly("initial_poses",
                             [](const CoreScenario& c) {
                               const Scenario& s = c.scenario;
                               const Pose& l = s.leader.initial_pose();
                               std::vector<std::vector<double>> p{{l.x, l.y, l.theta}};
                               for (const RobotSpec& r : s.robots)
                                 p.push_back({r.initial_pose.x, r.initial_pose.y, r.initial_pose.theta});
                               return p;
                             })
      .def_property_readonly("law", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return std::string(law_name(s.controller.law)); })
      .def_property_readonly("kv", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.controller.gains.kv; })
      .def_property_readonly("komega", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.controller.gains.komega; })
      .def_property_readonly("period_s", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.controller.period_s; })
      .def_property_readonly("t_final_s", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.simulation.t_final_s; })
      .def_property_readonly("output_period_s", [](const CoreScenario& c) {
                               const Scenario& s = c.scenario; return s.simulation.output_period_s; });

  m.def("load", &cotrack::python::load, py::arg("text"), py::arg("source"), py::arg("overrides"),
        py::arg("require_spanning_tree") = true, "load_scenario_text: InputError for bad input.");
  m.def(
      "read_scenario_file",
      [](const std::string& path) {
        py::gil_scoped_release nogil;
        return read_scenario_file(path);
      },
      py::arg("path"), "The file's text, read as the CLI reads it (regular files, at most 1 MiB).");
  m.def("scenario_yaml", &scenario_yaml, py::arg("text"), py::arg("source"), py::arg("overrides"),
        "The document with the overrides applied, as YAML.");
  m.attr("paper_yaml") = std::string(embedded::kPaperScenario);
  m.attr("paper_source") = std::string("<embedded paper scenario>");
  m.def("simulate", &cotrack::python::simulate, py::arg("scenario"), py::arg("lyapunov"), py::arg("engine"), py::arg("progress"));
  m.def("analyze", &cotrack::python::analyze, py::arg("scenario"), py::arg("empirical"), py::arg("sweep_period"),
        py::arg("progress"));
  m.def("sweep", &cotrack::python::sweep, py::arg("text"), py::arg("source"), py::arg("overrides"), py::arg("runs"), py::arg("seed"),
        py::arg("initial"), py::arg("graph"), py::arg("params"), py::arg("threads"), py::arg("shard"),
        py::arg("shards"), py::arg("progress"));
  m.def("_bench_cpp_run", &cotrack::python::bench_cpp_run, py::arg("scenario"),
        "The C++ side of bench/python_simulate.py (BM_PaperRunReport's work); not an API.");
  m.def("fleet", &cotrack::python::fleet, py::arg("scenario"), py::arg("robots"), py::arg("graph"),
        py::arg("initial"), py::arg("seed"), py::arg("threads"), py::arg("record"), py::arg("progress"));
}
