# Shared by the ctest drivers of the checks that run on Node with npm packages
# (tests/live/check.sh, tests/mcap/check.sh). Sourced after `src` (the source tree) and `npm_dir`
# (where the packages go) are set. A missing tool or package skips the test: exit 77, one line.

skip() { echo "skipped: $*"; exit 77; }

# npm_install DIR PACKAGE: `npm ci` of tests/DIR's package-lock.json into $npm_dir, unless the
# same lock is installed there already (PACKAGE present), then exit 0; skipped without npm or
# the registry.
npm_install() {
  local dir=$1 package=$2
  command -v npm >/dev/null 2>&1 || skip "no npm on PATH for $package"
  mkdir -p "$npm_dir"
  if cmp -s "$src/tests/$dir/package-lock.json" "$npm_dir/package-lock.json" && [ -d "$npm_dir/node_modules/$package" ]; then
    exit 0
  fi
  cp "$src/tests/$dir/package.json" "$src/tests/$dir/package-lock.json" "$npm_dir/"
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error) >"$npm_dir/npm.log" 2>&1 ||
    skip "npm ci of tests/$dir failed (is the npm registry reachable?): $npm_dir/npm.log"
  exit 0
}

# claim_loopback_domain: DDS confined to 127.0.0.1 (config/cyclonedds-loopback.xml), on a domain
# id of this test's own by the lock protocol of tests/support/loopback_dds.hpp (an exclusive
# flock on fd 9, held while the test runs); sets `domain`.
claim_loopback_domain() {
  export CYCLONEDDS_URI="file://$src/config/cyclonedds-loopback.xml"
  unset ROS_DOMAIN_ID
  domain=""
  local id
  for id in $(seq 211 229); do
    exec 9>"/tmp/cotrack-dds-domain-$id.lock"
    if flock -n 9; then domain=$id; return 0; fi
    exec 9>&-
  done
  echo "no free DDS domain id in 211..229"
  exit 1
}
