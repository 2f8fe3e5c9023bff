#!/usr/bin/env bash
# psctl against the simulated board over pssim's pty (real time, or --speed for the slow plant).
# Usage: psctl_session.sh CASE PSCTL PSSIM APP_HEX BOOT_HEX
#   params      pull -> edit -> push --save -> power cycle (pssim --eeprom) -> pull: identical
#   refusals    a bad line, an out-of-range value, a set the firmware refuses: nothing changes
#   tune-rc     step + tune on the RC: K = 1 +- 2 %, T = 0.5 s +- 3 %
#   tune-fopdt  step + tune on K e^(-Ls)/(Ts+1), L = 9 s, T = 100 s time-scaled by 1/10: L, T within 5 %
#   image       eeprom-image written by avrdude through the bootloader: the firmware boots with it;
#               psctl flash uploads the application the same way
#   link        a missing port, a port nobody answers on, a device that answers something else,
#               Ctrl-C during a step: clear messages, exit status 3 / 130, the mode restored
set -euo pipefail
case_=$1 psctl=$2 pssim=$3 app=$4 boot=$5
work=$(mktemp -d)
link=$work/board
sim_pid=
stop_sim() {
    if [ -n "$sim_pid" ]; then kill "$sim_pid" 2>/dev/null || true; wait "$sim_pid" 2>/dev/null || true; fi
    sim_pid=
}
trap 'stop_sim; rm -rf "$work"' EXIT
start_sim() {  # pssim arguments
    rm -f "$link"
    "$pssim" --pty "$link" --duration 900 "$@" >"$work/sim.log" 2>&1 &
    sim_pid=$!
    for _ in $(seq 100); do [ -e "$link" ] && break; sleep 0.1; done
    [ -e "$link" ] || { echo "no pty link"; cat "$work/sim.log"; exit 1; }
}
ps() { "$psctl" --port "$link" "$@"; }
fail() { echo "FAIL: $*"; exit 1; }
# name=value of a parameter file, numbers with three decimals (the pulled file's dated header dropped)
values() { grep -v '^#' "$1" | awk 'NF >= 3 { v = $3; if (v ~ /^[0-9.]+$/) v = sprintf("%.3f", v); print $1 "=" v }'; }
within() {  # within VALUE EXPECTED RELATIVE: |VALUE - EXPECTED| <= RELATIVE * EXPECTED
    awk -v v="$1" -v e="$2" -v r="$3" 'BEGIN { d = v - e; if (d < 0) d = -d; exit !(d <= r * e) }'
}

case $case_ in
params)
    start_sim --firmware "$app" --eeprom "$work/ee.bin"
    ps params pull "$work/a.txt"
    sed -e 's/^kr = [0-9.]*/kr = 1.25/' -e 's/^tv = [0-9.]*/tv = 0.05/' -e 's/^w = [0-9.]*/w = 2.5/' \
        -e 's/^algo = [a-z-]*/algo = euler-pi/' "$work/a.txt" >"$work/b.txt"
    ps params push --save "$work/b.txt"
    stop_sim  # the EEPROM file is written at exit: the next start is a power cycle
    start_sim --firmware "$app" --eeprom "$work/ee.bin"
    ps params pull "$work/c.txt"
    diff <(values "$work/b.txt") <(values "$work/c.txt") || fail "the pulled set differs from the pushed one"
    grep -q "^kr = 1.250 " "$work/c.txt" && grep -q "^algo = euler-pi " "$work/c.txt" || fail "values lost: $(cat "$work/c.txt")"
    ;;
refusals)
    start_sim --firmware "$app"
    ps params pull "$work/before.txt"
    printf 'kr = 2\nti = slow\n' >"$work/bad.txt"
    if ps params push "$work/bad.txt" 2>"$work/err.txt"; then fail "a bad line was accepted"; fi
    grep -q "bad.txt:2: ti = slow: bad number" "$work/err.txt" || fail "message: $(cat "$work/err.txt")"
    printf 'ti = 0.4\nkr = 31\n' >"$work/range.txt"
    rc=0; ps params push "$work/range.txt" 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 2 ] || fail "out of range: exit status $rc"
    grep -q "range.txt:2: kr = 31: out of range (0.000 .. 30.000)" "$work/err.txt" || fail "message: $(cat "$work/err.txt")"
    # valid lines, but a combination the fixed-point law refuses (docs/protocol.md): restored
    printf 'ti = 0.2\nkr = 15\n' >"$work/refused.txt"
    rc=0; ps params push "$work/refused.txt" 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 1 ] || fail "refused: exit status $rc"
    grep -q "refused.txt:2: kr = 15.000: 'set kr 15.000': gain too high for fixed point" "$work/err.txt" ||
        fail "message: $(cat "$work/err.txt")"
    ps params pull "$work/after.txt"
    diff <(values "$work/before.txt") <(values "$work/after.txt") || fail "the device changed"
    ;;
tune-rc)
    start_sim --firmware "$app"
    ps step --from 0.5 --to 3.0 --duration 4 --csv "$work/step.csv"
    "$psctl" tune --csv "$work/step.csv" | tee "$work/tune.txt"
    read -r k t < <(sed -n 's/^  K = \([0-9.]*\) *T = \([0-9.]*\) s.*/\1 \2/p' "$work/tune.txt")
    within "$k" 1.0 0.02 || fail "K = $k"
    within "$t" 0.5 0.03 || fail "T = $t"
    ps status | grep -q "mode=auto" || fail "the mode was not restored"
    # a closed-loop capture with its plot: the RC follows w = 2 V
    ps set w 2 >/dev/null
    ps log --duration 3 --csv "$work/log.csv" --plot "$work/log.png"
    head -1 "$work/log.csv" | grep -q "^t_s,n,w_V,y_V,m_V,u_V,e_V,mode,sat$" || fail "CSV header"
    rows=$(( $(wc -l <"$work/log.csv") - 1 ))
    [ "$rows" -ge 27 ] || fail "$rows rows for 3 s at T_v = 0.11 s"
    y_end=$(tail -1 "$work/log.csv" | cut -d, -f4)
    within "$y_end" 2.0 0.02 || fail "y = $y_end V at the end of the capture"
    [ "$(head -c 4 "$work/log.png" | od -An -tx1 | tr -d ' ')" = "89504e47" ] || fail "no PNG"
    ;;
tune-fopdt)
    start_sim --firmware "$app" --plant fopdt:0.8,0.9,10 --speed 10
    ps --timeout 1 step --from 0.5 --to 4.5 --settle 60 --duration 60 --csv "$work/step.csv"
    "$psctl" tune --csv "$work/step.csv" --model fopdt | tee "$work/tune.txt"
    read -r k t l < <(sed -n 's/^  K = \([0-9.]*\) *T = \([0-9.]*\) s *L = \([0-9.]*\) s.*/\1 \2 \3/p' "$work/tune.txt")
    within "$l" 0.9 0.05 || fail "L = $l"
    within "$t" 10 0.05 || fail "T = $t"
    within "$k" 0.8 0.02 || fail "K = $k"
    ;;
image)
    printf 'kr = 1.5\nti = 0.4\nw = 2.0\nalgo = bilinear-pi\n' >"$work/p.txt"
    "$psctl" eeprom-image --params "$work/p.txt" --out "$work/ee.hex"
    start_sim --firmware "$app" --bootloader "$boot"
    sleep 1.5  # the bootloader's listening after power-on
    ps status >/dev/null
    # the application sees avrdude's sync and resets into the bootloader
    timeout 60 avrdude -c arduino -p m168 -P "$link" -b 38400 -U eeprom:w:"$work/ee.hex":i >"$work/avrdude.log" 2>&1 ||
        { cat "$work/avrdude.log"; fail "avrdude"; }
    sleep 1
    ps params pull "$work/back.txt"
    for kv in "kr = 1.500" "ti = 0.400" "w = 2.000" "algo = bilinear-pi" "tv = 0.110"; do
        grep -q "^$kv " "$work/back.txt" || fail "booted without '$kv': $(values "$work/back.txt")"
    done
    ps events | grep -q "upgraded" && fail "an EEPROM write is not an upgrade" || true
    ps flash "$app" >"$work/flash.log" 2>&1 || { cat "$work/flash.log"; fail "psctl flash"; }
    grep -q "entered its bootloader" "$work/flash.log" && grep -q "bytes of flash verified" "$work/flash.log" ||
        { cat "$work/flash.log"; fail "psctl flash output"; }
    sleep 1
    ps events | grep -q "upgraded" || fail "no 'upgraded' event after psctl flash"
    ;;
link)
    rc=0; "$psctl" --port "$work/none" status 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 3 ] && grep -q "cannot open the port: No such file or directory" "$work/err.txt" || fail "missing port: $rc $(cat "$work/err.txt")"
    rc=0; "$psctl" status --port "$work/none" 2>"$work/err.txt" || rc=$?  # the port after the command works too
    [ "$rc" -eq 3 ] || fail "--port after the command: $rc $(cat "$work/err.txt")"
    # a silent device: a pty whose other end reads and never writes
    socat PTY,link="$work/silent",raw,echo=0 EXEC:"sleep 20" &
    silent_pid=$!
    for _ in $(seq 50); do [ -e "$work/silent" ] && break; sleep 0.1; done
    rc=0; "$psctl" --port "$work/silent" --timeout 1 status 2>"$work/err.txt" || rc=$?
    kill "$silent_pid" 2>/dev/null || true
    [ "$rc" -eq 3 ] && grep -q "no answer to 'version' within 1 s" "$work/err.txt" || fail "silent: $rc $(cat "$work/err.txt")"
    # something else on the other end: the bootloader alone answers text with STK500 bytes
    start_sim --firmware none --bootloader "$boot"
    rc=0; ps --timeout 1 status 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 3 ] && grep -q "answers something else" "$work/err.txt" || fail "bootloader: $rc $(cat "$work/err.txt")"
    stop_sim
    # Ctrl-C in the middle of a step: the step ends, the board is back in auto
    start_sim --firmware "$app"
    "$psctl" --port "$link" step --from 0.5 --to 3 --duration 30 --csv "$work/s.csv" >"$work/step.out" 2>&1 &
    step_pid=$!
    sleep 4
    kill -INT "$step_pid"
    rc=0; wait "$step_pid" || rc=$?
    [ "$rc" -eq 130 ] || { cat "$work/step.out"; fail "Ctrl-C: exit status $rc"; }
    ps status | grep -q "mode=auto" || fail "the mode was not restored after Ctrl-C"
    # Ctrl-C in the middle of a log: the capture so far is written, and the board stops logging
    "$psctl" --port "$link" log --duration 60 --csv "$work/l.csv" >"$work/log.out" 2>&1 &
    log_pid=$!
    sleep 3
    kill -INT "$log_pid"
    rc=0; wait "$log_pid" || rc=$?
    [ "$rc" -eq 130 ] || { cat "$work/log.out"; fail "Ctrl-C during log: exit status $rc"; }
    [ "$(wc -l <"$work/l.csv")" -ge 10 ] || fail "the capture before Ctrl-C was not written"
    quiet=$( (sleep 1) | timeout 5 socat - "$link",raw,echo=0 | grep -c "^n:" || true)
    [ "$quiet" -eq 0 ] || fail "the board still sends data lines after Ctrl-C ($quiet in 1 s)"
    ;;
*) echo "unknown case $case_"; exit 2 ;;
esac
echo "PASS $case_"
