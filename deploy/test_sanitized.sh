#!/usr/bin/env bash
# Builds the project with a sanitizer into its own folder and runs the unit and integration
# tests there (issue 9):
#   deploy/test_sanitized.sh address   # ASan + UBSan (+ LSan), build_asan/
#   deploy/test_sanitized.sh thread    # TSan, build_tsan/
# Further arguments go to ctest (e.g. -R mapper). MAV_SANITIZE_LABELS picks other labels
# (default 'unit|integration'; e2e flights run in simulated real time, too slow sanitized).
# Needs the packages of deploy/setup.sh (the sanitizer runtimes come with g++).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitizer="${1:-address}"
[ $# -gt 0 ] && shift
case "$sanitizer" in
  address) build="$root/build_asan" ;;
  thread) build="$root/build_tsan" ;;
  *) echo "test_sanitized: unknown sanitizer '$sanitizer' (allowed: address, thread)" >&2; exit 2 ;;
esac

start=$(date +%s)
log="$(mktemp)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAV_SANITIZE="$sanitizer" \
  -DMAV_BUILD_BENCHMARKS=OFF > "$log" 2>&1 || { cat "$log"; exit 1; }
rm -f "$log"
# Everything: the unit and integration tests start the component executables of build/bin.
cmake --build "$build" -j "${MAV_JOBS:-2}" > "$build/build.log" 2>&1 || { tail -n 80 "$build/build.log"; exit 1; }
built=$(date +%s)
echo "test_sanitized: $sanitizer build into $build in $((built - start)) s"

# mcap_interop_test reads our files with the npm @mcap/core reader, viewer_test checks the viewer
# with the npm @foxglove/ws-protocol client (each a no-op once installed).
sh "$root/tests/interop/mcap/install.sh" > /dev/null
sh "$root/tests/interop/foxglove/install.sh" > /dev/null

cd "$build"
status=0
ctest --output-on-failure -j "${MAV_JOBS:-2}" -L "${MAV_SANITIZE_LABELS:-unit|integration}" "$@" || status=$?
echo "test_sanitized: $sanitizer tests in $(($(date +%s) - built)) s"
exit "$status"
