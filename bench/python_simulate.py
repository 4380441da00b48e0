"""cotrack.simulate(cotrack.paper_scenario()) against the same work in C++ alone
(cotrack._core._bench_cpp_run: BM_PaperRunReport's request, run and report, without the
arrays), one call after the other in this process so that both see the same load; the
medians of each and of their differences. Prints one JSON line for scripts/bench --only python."""
import json
import statistics
import time

import cotrack
from cotrack import _core

scenario = cotrack.paper_scenario()
for _ in range(5):
    cotrack.simulate(scenario)
    _core._bench_cpp_run(scenario._core)
py, cpp, diff = [], [], []
deadline = time.perf_counter() + 4.0
while len(py) < 100 or (time.perf_counter() < deadline and len(py) < 1000):
    t0 = time.perf_counter()
    _core._bench_cpp_run(scenario._core)
    t1 = time.perf_counter()
    cotrack.simulate(scenario)
    t2 = time.perf_counter()
    cpp.append(t1 - t0)
    py.append(t2 - t1)
    diff.append((t2 - t1) - (t1 - t0))
print(json.dumps({"wall_s": statistics.median(py), "cpp_wall_s": statistics.median(cpp),
                  "overhead_s": statistics.median(diff), "repetitions": len(py), "min_s": min(py),
                  "cpp_min_s": min(cpp)}))
