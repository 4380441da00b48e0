#!/usr/bin/env bash
# ctest driver of the independent Foxglove WebSocket client (tests/live/check_live.mjs,
# docs/viewer.md "Live").
#   check.sh install SOURCE_DIR WORK_DIR           npm ci of package-lock.json into WORK_DIR/npm
#   check.sh client  SOURCE_DIR WORK_DIR COTRACK   `cotrack view --live` and a lockstep sim-time launch
#   check.sh launch-view SOURCE_DIR WORK_DIR COTRACK   `cotrack launch --view 0` serving the fleet itself
#   check.sh bench   SOURCE_DIR WORK_DIR COTRACK   a real-time launch of scenarios/chain20.yaml (bench)
#   check.sh browser SOURCE_DIR WORK_DIR COTRACK CHROMIUM   the page's live mode (tests/view/browser_live_test.mjs)
# Exits 77 (ctest: skipped) with one line when Node, npm or the registry's packages are missing.
set -euo pipefail
mode=$1 src=$2 work=$3 cli=${4:-}
npm_dir=$work/npm
skip() { echo "skipped: $*"; exit 77; }

command -v node >/dev/null 2>&1 || skip "no node on PATH (Debian's nodejs) for the Foxglove client"
if [ "$mode" = install ]; then
  command -v npm >/dev/null 2>&1 || skip "no npm on PATH for @foxglove/ws-protocol"
  mkdir -p "$npm_dir"
  if cmp -s "$src/tests/live/package-lock.json" "$npm_dir/package-lock.json" && [ -d "$npm_dir/node_modules/@foxglove/ws-protocol" ]; then
    exit 0
  fi
  cp "$src/tests/live/package.json" "$src/tests/live/package-lock.json" "$npm_dir/"
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error) >"$npm_dir/npm.log" 2>&1 ||
    skip "npm ci of tests/live failed (is the npm registry reachable?): $npm_dir/npm.log"
  exit 0
fi
if [ "$mode" != browser ]; then
  [ -d "$npm_dir/node_modules/@foxglove/ws-protocol" ] || skip "@foxglove/ws-protocol is not installed in $npm_dir (the live_npm_install test)"
  # The script beside its node_modules, so that Node resolves the packages from there.
  cp "$src/tests/live/check_live.mjs" "$npm_dir/"
fi
# Loopback only, on a domain id of this test's own: the lock protocol of
# tests/support/loopback_dds.hpp (an exclusive flock held while the test runs).
export CYCLONEDDS_URI="file://$src/config/cyclonedds-loopback.xml"
unset ROS_DOMAIN_ID
domain=""
for id in $(seq 211 229); do
  exec 9>"/tmp/cotrack-dds-domain-$id.lock"
  if flock -n 9; then domain=$id; break; fi
  exec 9>&-
done
[ -n "$domain" ] || { echo "no free DDS domain id in 211..229"; exit 1; }
mkdir -p "$work"
case "$mode" in
  launch-view) exec timeout 400 node "$npm_dir/check_live.mjs" --launch-view --cli "$cli" --source "$src" --work "$work" --domain "$domain" ;;
  client) exec timeout 400 node "$npm_dir/check_live.mjs" --cli "$cli" --source "$src" --work "$work" --domain "$domain" ;;
  bench) exec timeout 400 node "$npm_dir/check_live.mjs" --bench --cli "$cli" --source "$src" --work "$work" --domain "$domain" "${@:5}" ;;
  browser) exec timeout 400 node "$src/tests/view/browser_live_test.mjs" --cli "$cli" --web-src "$src/web" --chromium "$5" \
      --domain "$domain" "${@:6}" ;;
  *) echo "check.sh: unknown mode $mode"; exit 2 ;;
esac
