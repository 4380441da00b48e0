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
# shellcheck source=../support/npm_driver.sh
source "$src/tests/support/npm_driver.sh"

command -v node >/dev/null 2>&1 || skip "no node on PATH (Debian's nodejs) for the Foxglove client"
[ "$mode" = install ] && npm_install live @foxglove/ws-protocol
if [ "$mode" != browser ]; then
  [ -d "$npm_dir/node_modules/@foxglove/ws-protocol" ] || skip "@foxglove/ws-protocol is not installed in $npm_dir (the live_npm_install test)"
  # The script beside its node_modules, so that Node resolves the packages from there.
  cp "$src/tests/live/check_live.mjs" "$npm_dir/"
fi
claim_loopback_domain
mkdir -p "$work"
case "$mode" in
  launch-view) exec timeout 400 node "$npm_dir/check_live.mjs" --launch-view --cli "$cli" --source "$src" --work "$work" --domain "$domain" ;;
  client) exec timeout 400 node "$npm_dir/check_live.mjs" --cli "$cli" --source "$src" --work "$work" --domain "$domain" ;;
  bench) exec timeout 400 node "$npm_dir/check_live.mjs" --bench --cli "$cli" --source "$src" --work "$work" --domain "$domain" "${@:5}" ;;
  browser) exec timeout 400 node "$src/tests/view/browser_live_test.mjs" --cli "$cli" --web-src "$src/web" --chromium "$5" \
      --domain "$domain" "${@:6}" ;;
  *) echo "check.sh: unknown mode $mode"; exit 2 ;;
esac
