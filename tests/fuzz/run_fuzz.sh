#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/CMakeLists.txt, clang) into build-fuzz/ and runs each for RUNS
# executions, JOBS targets at a time, each on a scratch copy of its seed corpus tests/fuzz/corpus/NAME
# (the checked-in corpus never grows). Prints a line per target: executions, seconds, result; a crash's
# input is kept as build-fuzz/crashes/NAME/crash-* (docs/testing.md: how to replay it).
#   tests/fuzz/run_fuzz.sh RUNS [JOBS] [NAME...]     (./run fuzz: 10^7, ./run fuzz-smoke: 10^5)
# Exit status 1 if any target failed.
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:?RUNS}
jobs=${2:-2}
shift $(($# < 2 ? $# : 2))
out=${PSC_FUZZ_BUILD:-build-fuzz}  # the build tree (another one: to time a build from scratch)
log=${TMPDIR:-/tmp}/pscontrol-run.$(id -u)
mkdir -p "$log"

t0=$(date +%s)
if ! { cmake -S tests/fuzz -B "$out" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo &&
       cmake --build "$out" -j"$jobs"; } >"$log/fuzz-build.log" 2>&1; then
    grep -n -E -A4 "(CMake Error|error:|undefined reference)" "$log/fuzz-build.log" | head -60 >&2 || true
    echo "fuzz: the build failed (log: $log/fuzz-build.log)" >&2
    exit 1
fi
echo "fuzz: build $(($(date +%s) - t0)) s"

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi

# one target: its result line on stdout, its whole output in $out/logs/NAME.log
run_one() {
    local name=$1 runs=$2 out=$3
    local scratch=$out/scratch/$name crashes=$out/crashes/$name
    rm -rf "$scratch" && mkdir -p "$scratch" "$crashes" "$out/logs"
    cp tests/fuzz/corpus/"$name"/* "$scratch"/
    # text inputs: a few dozen lines are enough to reach every branch, and short inputs run fast; the
    # ELF target starts from whole (stripped) images
    local max_len=512 t0 rc=0
    # The ELF target starts from whole stripped images; in a smoke (< 10^7 runs) it gets a tenth of the
    # runs: libsimavr's and libelf's readers are not instrumented, so its coverage saturates early.
    if [ "$name" = fuzz_elf ]; then
        max_len=16384
        [ "$runs" -ge 10000000 ] || runs=$((runs / 10))
    fi
    # a smoke (CI) is the same every time: libFuzzer's seed fixed; the long runs explore with a random one
    local seed=()
    [ "$runs" -ge 10000000 ] || seed=(-seed=1)
    t0=$(date +%s.%N)
    # libsimavr's own never-freed allocations (the ELF target) are suppressed as in ./run test-asan
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 LSAN_OPTIONS=suppressions=$PWD/tests/sanitizer/lsan.supp \
        "$out/bin/$name" "${seed[@]}" -runs="$runs" -max_len=$max_len -print_final_stats=1 -artifact_prefix="$crashes/" \
        "$scratch" >"$out/logs/$name.log" 2>&1 || rc=$?
    local secs execs
    secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/logs/$name.log" | tail -1)
    if [ "$rc" -eq 0 ]; then
        printf '%-18s %10s execs %8s s  %8.0f/s  ok\n' "$name" "${execs:-?}" "$secs" \
            "$(awk -v n="${execs:-0}" -v s="$secs" 'BEGIN { print (s > 0 ? n / s : 0) }')"
    else
        printf '%-18s %10s execs %8s s  FAILED (rc %d): %s; input %s\n' "$name" "${execs:-?}" "$secs" "$rc" \
            "$(grep -m1 -E 'check failed|ERROR: (AddressSanitizer|libFuzzer)|runtime error' "$out/logs/$name.log" | cut -c1-160)" \
            "$(ls -t "$crashes"/* 2>/dev/null | head -1)"
        return 1
    fi
}
export -f run_one

t1=$(date +%s)
rc=0
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {} "$runs" "$out" || rc=1
echo "fuzz: ${#targets[@]} targets x $runs runs: $(($(date +%s) - t1)) s (build and runs: $(($(date +%s) - t0)) s)"
exit $rc
