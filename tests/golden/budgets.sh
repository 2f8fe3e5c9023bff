#!/usr/bin/env bash
# The cycle and size budgets (docs/testing.md): measures the worst-case cycles of each interrupt
# of the ATmega88 application over the fig12 and fig13 runs (golden_budgets), the worst-case update of
# each control law (bench_controllers' max column) and the flash bytes (text + data) of the images, then
#   check:  fails when one measurement exceeds its entry in TABLE by more than its margin, naming it;
#   update: rewrites TABLE with the measurements.
# Usage: budgets.sh check|update BUILD_DIR TABLE AVR_SIZE
set -euo pipefail
mode=$1 build=$2 table=$3 avr_size=$4
# The margins (one place; the table's header repeats them): cycles may grow by 5 % (at least 1 cycle),
# an image by 16 bytes, before the check fails. Shrinking never fails.
CYCLE_MARGIN_PCT=5
SIZE_MARGIN_BYTES=16
IMAGES="pscontrol.elf psboot.elf pscontrol-atmega168.elf pscontrol-atmega328p.elf"

measure() {
    "$build/bin/golden_budgets" "$build/fw/pscontrol.elf"
    "$build/bin/bench_controllers" | awk '$1 == "law" { on = 1; next } on && NF == 0 { exit } on { print "law", $1, $5 }'
    for image in $IMAGES; do
        "$avr_size" "$build/fw/$image" | awk -v n="$image" 'NR == 2 { print "size", n, $1 + $2 }'
    done
}
measured=$(measure)
[ -n "$measured" ] || { echo "budgets: nothing measured" >&2; exit 1; }

if [ "$mode" = update ]; then
    {
        echo "# Cycle and size budgets, written by ./run golden-update (tests/golden/budgets.sh; docs/testing.md)."
        echo "# KIND NAME VALUE: isr = worst-case cycles from vector entry to reti over fig12 + fig13 (ATmega88 image),"
        echo "# law = worst-case cycles of one update (bench_controllers), size = flash bytes (text + data)."
        echo "# The check fails when cycles grow by more than ${CYCLE_MARGIN_PCT} % (at least 1) or a size by more than ${SIZE_MARGIN_BYTES} B."
        echo "$measured"
    } > "$table"
    echo "budgets: $(echo "$measured" | wc -l) entries written to $table"
    exit 0
fi
[ "$mode" = check ] || { echo "usage: budgets.sh check|update BUILD_DIR TABLE AVR_SIZE" >&2; exit 2; }

awk -v cpct="$CYCLE_MARGIN_PCT" -v sbytes="$SIZE_MARGIN_BYTES" '
    FNR == NR { if ($1 !~ /^#/ && NF == 3) budget[$1 " " $2] = $3; next }
    {
        key = $1 " " $2; seen[key] = 1
        if (!(key in budget)) { printf "budgets: %s = %d has no entry in the table (./run golden-update)\n", key, $3; bad = 1; next }
        b = budget[key]
        if ($1 == "size") { limit = b + sbytes; how = "+" sbytes " B" }
        else { m = int(b * cpct / 100 + 0.999999); if (m < 1) m = 1; limit = b + m; how = "+" cpct " %" }
        if ($3 > limit) { printf "budgets: FAIL %s grew from %d to %d (limit %d, %s)\n", key, b, $3, limit, how; bad = 1 }
        else printf "budgets: ok   %-36s %6d (budget %d, limit %d)\n", key, $3, b, limit
    }
    END {
        for (k in budget) if (!(k in seen)) { printf "budgets: %s is in the table but no longer measured\n", k; bad = 1 }
        exit bad
    }' "$table" <(echo "$measured")
