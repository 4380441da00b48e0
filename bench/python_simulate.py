"""The wall time of cotrack.simulate(cotrack.paper_scenario()): the median of repetitions,
after a warm-up; prints one JSON line for scripts/bench (--only python)."""
import json
import statistics
import time

import cotrack

scenario = cotrack.paper_scenario()
for _ in range(5):
    cotrack.simulate(scenario)
times = []
deadline = time.perf_counter() + 3.0
while len(times) < 50 or (time.perf_counter() < deadline and len(times) < 500):
    t0 = time.perf_counter()
    cotrack.simulate(scenario)
    times.append(time.perf_counter() - t0)
print(json.dumps({"wall_s": statistics.median(times), "repetitions": len(times), "min_s": min(times)}))
