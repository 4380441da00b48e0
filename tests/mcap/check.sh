#!/usr/bin/env bash
# ctest driver of the independent MCAP reader (tests/mcap/check_mcap.mjs, docs/recording.md).
#   check.sh install SOURCE_DIR WORK_DIR            npm ci of package-lock.json into WORK_DIR/npm
#   check.sh run     SOURCE_DIR WORK_DIR COTRACK    `cotrack run --mcap`, read back and compared
#   check.sh launch  SOURCE_DIR WORK_DIR COTRACK    a lockstep sim-time `cotrack launch --mcap`, likewise
# Exits 77 (ctest: skipped) with one line when Node, npm or the registry's packages are missing.
set -euo pipefail
mode=$1 src=$2 work=$3 cli=${4:-}
npm_dir=$work/npm
# shellcheck source=../support/npm_driver.sh
source "$src/tests/support/npm_driver.sh"

command -v node >/dev/null 2>&1 || skip "no node on PATH (Debian's nodejs) for the MCAP reader"
[ "$mode" = install ] && npm_install mcap @mcap/core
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
    claim_loopback_domain
    # cmd_vel as TwistStamped here (a run writes Twist): both schemas decoded.
    timeout 300 "$cli" launch --sim-time --real-time-factor 0 --duration 2 --domain "$domain" --cmd-vel twist-stamped \
      --out "$out" --mcap "$out/fleet.mcap" >"$work/launch.log" 2>&1 || { cat "$work/launch.log"; exit 1; }
    exec node "$npm_dir/check_mcap.mjs" --launch --mcap "$out/fleet.mcap" --trajectory "$out/trajectory.csv" \
      --scenario "$src/scenarios/paper.yaml"
    ;;
  *) echo "check.sh: unknown mode $mode"; exit 2 ;;
esac
