#!/usr/bin/env bash
# Runs the libFuzzer harnesses of a -DMAV_FUZZ=ON build, one after the other, each on a copy of
# its seed corpus (tests/fuzz/corpus/<harness>) in a temporary folder, and prints a table:
# harness, inputs run, executions per second, crashes. Builds nothing (see tests/fuzz/README.md).
#
#   tests/fuzz/run_fuzzers.sh [--runs N] [--max-time S] [--build DIR] [--out DIR] [HARNESS...]
#
#   --runs N      inputs per harness (default 1000000)
#   --max-time S  guard: stop a harness after S seconds even if it has not run N (default 7200)
#   --build DIR   the MAV_FUZZ=ON build folder (default build_fuzz beside this repository's root)
#   --out DIR     logs, the grown corpora and crash artifacts (default a new folder under /tmp)
#   HARNESS...    only these (names as fuzz_cdr or cdr); default every fuzz_* binary of the build
#
# Exit status 0 when no harness crashed, hung, ran out of memory or reported a sanitizer finding.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
runs=1000000
max_time=7200
build="$repo/build_fuzz"
out=""
only=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --max-time) max_time="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    -*) echo "run_fuzzers.sh: unknown option $1" >&2; exit 2 ;;
    *) only+=("fuzz_${1#fuzz_}"); shift ;;
  esac
done

bin_dir="$build/fuzz"
if [[ ! -d "$bin_dir" ]]; then
  echo "run_fuzzers.sh: no $bin_dir: configure and build with -DMAV_FUZZ=ON first (tests/fuzz/README.md)" >&2
  exit 2
fi
harnesses=()
if [[ ${#only[@]} -gt 0 ]]; then
  harnesses=("${only[@]}")
else
  for b in "$bin_dir"/fuzz_*; do
    n="$(basename "$b")"
    [[ -x "$b" && "$n" != fuzz_make_seeds ]] && harnesses+=("$n")
  done
fi
[[ -z "$out" ]] && out="$(mktemp -d /tmp/mav_fuzz_run.XXXXXX)"
mkdir -p "$out"

export MAV_SOURCE_DIR="$repo"
# Leaks, UB and ASan reports all end the run (libFuzzer then writes the input as an artifact).
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"

printf '%-22s %10s %10s %8s %9s  %s\n' harness runs exec/s crashes seconds log
failed=0
for h in "${harnesses[@]}"; do
  bin="$bin_dir/$h"
  if [[ ! -x "$bin" ]]; then
    echo "run_fuzzers.sh: no harness $bin" >&2
    failed=1
    continue
  fi
  work="$out/$h"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  if [[ -d "$here/corpus/$h" ]]; then cp "$here/corpus/$h"/* "$work/corpus/" 2>/dev/null || true; fi
  log="$work/fuzz.log"
  start=$(date +%s)
  # TMPDIR: the harnesses' scratch files (datasets, recordings written per input) on tmpfs when
  # there is one: a disk-backed /tmp costs the file-based harnesses most of their speed.
  if [[ -d /dev/shm && -w /dev/shm ]]; then scratch="$(mktemp -d /dev/shm/mav_fuzz.XXXXXX)"; else scratch="$work/tmp"; fi
  mkdir -p "$scratch"
  set +e
  # -rss_limit_mb=4096: libFuzzer purges the allocator every second once RSS passes half the
  # limit; ASan's quarantine alone keeps a long run near 1 GiB, and with the 2 GiB default the
  # purges (madvise, TLB shootdowns) cut some harnesses to a fifth of their speed. A single
  # allocation above 2 GiB still counts as a finding (-malloc_limit_mb).
  TMPDIR="$scratch" "$bin" -runs="$runs" -max_total_time="$max_time" -timeout=10 -rss_limit_mb=4096 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" >"$log" 2>&1
  rc=$?
  set -e
  rm -rf "$scratch"
  seconds=$(( $(date +%s) - start ))
  executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  crashes=$(find "$work/artifacts" -type f | wc -l)
  if [[ $rc -ne 0 && $crashes -eq 0 ]]; then crashes="rc=$rc"; fi
  [[ "$crashes" != 0 ]] && failed=1
  printf '%-22s %10s %10s %8s %9s  %s\n' "$h" "${executed:-?}" "${speed:-?}" "$crashes" "$seconds" "$log"
done
echo "logs, grown corpora and artifacts: $out"
exit $failed
