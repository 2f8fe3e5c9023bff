#!/usr/bin/env bash
# The golden checker can fail: alter one event of a copy of a golden trace (its 20th event gets another
# value), replay it, and require exit status 4 with the cycle, both events and the chip's PC in the
# message. Usage: check_fails.sh PSSIM GOLDEN_FILE
set -euo pipefail
pssim=$1 golden=$2
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
# the copy beside the original's scenario: the header names it relative to the golden file's directory
copy="$(dirname "$golden")/.check_fails.$$.golden"
trap 'rm -rf "$dir" "$copy"' EXIT
line=$(grep -n -m 20 '^[0-9]' "$golden" | tail -1 | cut -d: -f1)
original=$(sed -n "${line}p" "$golden")
altered="$original-altered"
sed "${line}s/\$/-altered/" "$golden" > "$copy"
set +e
"$pssim" --golden-check "$copy" > "$dir/out" 2> "$dir/err"
rc=$?
set -e
cycle=${original%% *}
fail() { echo "FAIL: $*"; cat "$dir/err"; exit 1; }
[ "$rc" -eq 4 ] || fail "exit status $rc, expected 4"
grep -q "first difference at event 20, cycle $cycle " "$dir/err" || fail "no 'event 20, cycle $cycle' in the message"
grep -qF "expected: $altered" "$dir/err" || fail "the recorded (altered) event is not shown"
grep -qF "got:      $original" "$dir/err" || fail "the replayed event is not shown"
grep -q "the chip was at PC 0x" "$dir/err" || fail "no PC"
cp "$dir/err" "$dir/message"
# options given with --golden-check must be the recorded ones
if "$pssim" --golden-check "$golden" --plant first:1,0.5 > /dev/null 2> "$dir/err"; then fail "--plant accepted"; fi
grep -q -- "--plant differs from what" "$dir/err" || fail "no message for a differing --plant"
# and the unaltered file passes
"$pssim" --golden-check "$golden" > /dev/null 2> "$dir/err" || fail "the original trace does not pass"
echo "ok, the message was:"; cat "$dir/message"
