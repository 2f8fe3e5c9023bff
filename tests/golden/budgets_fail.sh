#!/usr/bin/env bash
# The budget check can fail and names what grew: a copy of the table with one cycle budget and one size
# lowered beyond their margins must fail, naming both. Usage: budgets_fail.sh BUILD_DIR TABLE AVR_SIZE
set -euo pipefail
build=$1 table=$2 avr_size=$3
copy=$(mktemp); out=$(mktemp); trap 'rm -f "$copy" "$out"' EXIT
awk '$1 == "isr" && !isr { $3 = int($3 * 0.9); isr = 1 } $1 == "size" && !size { $3 -= 17; size = 1 } { print }' "$table" > "$copy"
isr=$(awk '$1 == "isr" { print $2; exit }' "$table")
size=$(awk '$1 == "size" { print $2; exit }' "$table")
if bash "$(dirname "$0")/budgets.sh" check "$build" "$copy" "$avr_size" > "$out" 2>&1; then
    echo "FAIL: the check passed with lowered budgets"; cat "$out"; exit 1
fi
grep -q "FAIL isr $isr grew" "$out" || { echo "FAIL: isr $isr not named"; cat "$out"; exit 1; }
grep -q "FAIL size $size grew" "$out" || { echo "FAIL: size $size not named"; cat "$out"; exit 1; }
grep "FAIL" "$out"
