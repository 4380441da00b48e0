#!/usr/bin/env bash
# ctest driver of the independent MCAP reader (tests/mcap/check_mcap.mjs, docs/recording.md).
#   check.sh install SOURCE_DIR WORK_DIR            npm ci of package-lock.json into WORK_DIR/npm
#   check.sh run     SOURCE_DIR WORK_DIR COTRACK    `cotrack run --mcap`, read back and compared
#   check.sh launch  SOURCE_DIR WORK_DIR COTRACK    a lockstep sim-time `cotrack launch --mcap`, likewise
# Exits 77 (ctest: skipped) with one line when Node, npm or the registry's packages are missing.
set -euo pipefail
mode=$1 src=$2 work=$3 cli=${4:-}
npm_dir=$work/npm
skip() { echo "skipped: $*"; exit 77; }

command -v node >/dev/null 2>&1 || skip "no node on PATH (Debian's nodejs) for the MCAP reader"
if [ "$mode" = install ]; then
  command -v npm >/dev/null 2>&1 || skip "no npm on PATH for @mcap/core"
  mkdir -p "$npm_dir"
  if cmp -s "$src/tests/mcap/package-lock.json" "$npm_dir/package-lock.json" && [ -d "$npm_dir/node_modules/@mcap/core" ]; then
    exit 0
  fi
  cp "$src/tests/mcap/package.json" "$src/tests/mcap/package-lock.json" "$npm_dir/"
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error) >"$npm_dir/npm.log" 2>&1 ||
    skip "npm ci of tests/mcap failed (is the npm registry reachable?): $npm_dir/npm.log"
  exit 0
fi
[ -d "$npm_dir/node_modules/@mcap/core" ] || skip "@mcap/core is not installed in $npm_dir (the mcap_npm_install test)"
# The script beside its node_modules, so that Node resolves the packages from there.
cp "$src/tests/mcap/check_mcap.mjs" "$npm_dir/"
out=$work/$mode
rm -rf "$out"

case "$mode" in
  run)
    "$cli" run --set simulation.t_final=2 --out "$out" --mcap "$out/run.mcap" >"$work/run.log"
    exec node "$npm_dir/check_mcap.mjs" --mcap "$out/run.mcap" --trajectory "$out/trajectory.csv" \
      --scenario "$src/scenarios/paper.yaml"
    ;;
  launch)
    # Loopback only, on a domain id of this test's own: the lock protocol of
    # tests/support/loopback_dds.hpp (an exclusive flock held while the test runs).
    export CYCLONEDDS_URI="file://$src/config/cyclonedds-loopback.xml"
    domain=""
    for id in $(seq 211 229); do
      exec 9>"/tmp/cotrack-dds-domain-$id.lock"
      if flock -n 9; then domain=$id; break; fi
      exec 9>&-
    done
    [ -n "$domain" ] || { echo "no free DDS domain id in 211..229"; exit 1; }
    # cmd_vel as TwistStamped here (a run writes Twist): both schemas decoded.
    timeout 300 "$cli" launch --sim-time --real-time-factor 0 --duration 2 --domain "$domain" --cmd-vel twist-stamped \
      --out "$out" --mcap "$out/fleet.mcap" >"$work/launch.log" 2>&1 || { cat "$work/launch.log"; exit 1; }
    exec node "$npm_dir/check_mcap.mjs" --launch --mcap "$out/fleet.mcap" --trajectory "$out/trajectory.csv" \
      --scenario "$src/scenarios/paper.yaml"
    ;;
  *) echo "check.sh: unknown mode $mode"; exit 2 ;;
esac
