#!/usr/bin/env bash
# Bengtsson's heating-plant identification (§3.1) as a user would do it, on the simulated board:
# psctl step 20 % -> 60 % duty (1 V -> 3 V on the pin), then psctl tune --model fopdt --ts 4.4 finds
# K, L and T within 5 % of the plant's; the shell commands tune prints are sent to the board, which
# takes or refuses each set as tune said it would.
# Usage: identify_heater.sh PSCTL PSSIM APP_IMAGE [OUTDIR]
# OUTDIR (./run study heating): the capture and tune's outputs are kept there (step.csv, tune.txt, tune.json).
set -euo pipefail
psctl=$1 pssim=$2 app=$3 keep=${4:-}

# The plant: Bengtsson's heating plant as pssim models it (docs/simulation.md): K = 0.46 V/V (his
# K = 188/26215 counts/count is 0.459 V/V), L = 9 s, T = 100 s, 25.7 C ambient; start=30.3 starts it at
# rest at 20 % duty (1 V on the pin: 3.03 V at the sensor), so the board settles for only 20 s.
PLANT=heater:start=30.3
SETTLE=20
K=0.46 L=9 T=100
# Sampled at Bengtsson's T_s = 4.4 s (T_v = 1 s fits the same: K 0.462, L 8.79 s, T 100.0 s); ε = 1 (the
# default) puts the step on a sample instant, so u_V in the capture is exact. 44 s before the step (y0),
# 400 s after it (4 T); 944 s of the board's time at 40 times real time: about 25 s. Measured: K = 0.462,
# T = 100.05 s, L = 8.78 s: the ADC's floor (4.9 mV steps against a first slope of 9.2 mV/s) puts L about
# 0.2 s (2.4 %) early.
TV=4.4 PRE=44 DURATION=400 SPEED=40

work=$(mktemp -d)
link=$work/board
sim_pid=
trap 'if [ -n "$sim_pid" ]; then kill "$sim_pid" 2>/dev/null || true; wait "$sim_pid" 2>/dev/null || true; fi; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
within() {  # within VALUE EXPECTED RELATIVE: |VALUE - EXPECTED| <= RELATIVE * EXPECTED
    awk -v v="$1" -v e="$2" -v r="$3" 'BEGIN { d = v - e; if (d < 0) d = -d; exit !(d <= r * e) }'
}
ps() { "$psctl" --port "$link" "$@"; }
json_number() {  # json_number KEY FILE: the number of the first "KEY": line
    sed -n "s/^ *\"$1\": \([-0-9.e+]*\),*$/\1/p" "$2" | head -1
}

start=$(date +%s.%N)
"$pssim" --pty "$link" --firmware "$app" --plant "$PLANT" --speed "$SPEED" --duration 3000 >"$work/sim.log" 2>&1 &
sim_pid=$!
for _ in $(seq 100); do [ -e "$link" ] && break; sleep 0.1; done
[ -e "$link" ] || { cat "$work/sim.log"; fail "no pty link"; }

ps set tv "$TV" >/dev/null
ps step --from 1 --to 3 --settle "$SETTLE" --pre "$PRE" --duration "$DURATION" --csv "$work/step.csv"
"$psctl" tune --csv "$work/step.csv" --model fopdt --ts 4.4 --json >"$work/tune.json"
"$psctl" tune --csv "$work/step.csv" --model fopdt --ts 4.4 | tee "$work/tune.txt"
k=$(json_number k "$work/tune.json") l=$(json_number l_s "$work/tune.json") t=$(json_number t_s "$work/tune.json")
echo "recovered K = $k, L = $l s, T = $t s (plant $PLANT)"
within "$k" "$K" 0.05 || fail "K = $k, not $K +- 5 %"
within "$l" "$L" 0.05 || fail "L = $l s, not $L s +- 5 %"
within "$t" "$T" 0.05 || fail "T = $t s, not $T s +- 5 %"
grep -q '"table2": {' "$work/tune.json" && grep -q '"firmware": {' "$work/tune.json" || fail "no table2/firmware in the JSON"
grep -q "^  Euler PI      u = 1[34][0-9][0-9] e + 2[0-9][0-9] sum(e) " "$work/tune.txt" || fail "Table 2's Euler PI line"

# Each law's commands, as printed, from the defaults: all taken, or the last (kr) refused for the reason tune gave.
laws=0
while IFS= read -r line; do
    law=${line%%:*} cmds=${line#*: }
    refusal=$(grep -A1 -F "  $law: " "$work/tune.txt" | sed -n 's/^ *(the firmware refuses this set: \(.*\))$/\1/p')
    ps defaults >/dev/null
    IFS=';' read -ra list <<<"$cmds"
    n=${#list[@]} i=0
    for c in "${list[@]}"; do
        i=$((i + 1))
        read -r _ name value <<<"$c"
        rc=0; ps set "$name" "$value" >"$work/out.txt" 2>&1 || rc=$?
        if [ -n "$refusal" ] && [ "$i" -eq "$n" ]; then
            [ "$rc" -eq 1 ] && grep -qF "$refusal" "$work/out.txt" ||
                fail "$law: '$c' should be refused ($refusal): status $rc, $(cat "$work/out.txt")"
        else
            [ "$rc" -eq 0 ] || fail "$law: '$c' refused: $(cat "$work/out.txt")"
        fi
    done
    echo "$law: ${refusal:-taken}"
    laws=$((laws + 1))
done < <(sed -n 's/^  \(euler-pid*\|bilinear-pid*\): *\(set algo .*\)$/\1: \2/p' "$work/tune.txt")
[ "$laws" -eq 4 ] || fail "$laws laws' commands in tune's output, not 4"
ps status | grep -q "mode=auto" || fail "the board is not in auto mode"
echo "wall time $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
# (tune.txt without the temporary directory's name, so that a regenerated study differs only where it does)
if [ -n "$keep" ]; then
    mkdir -p "$keep" && cp "$work/step.csv" "$work/tune.json" "$keep/" && sed "s|$work/||g" "$work/tune.txt" >"$keep/tune.txt"
fi
