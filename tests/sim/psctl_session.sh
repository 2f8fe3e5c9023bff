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
#   chatter     a port that talks without answering: exit 3 within --timeout; SIGTERM acts at once;
#               a firmware of an unknown protocol: refused, exit 3
#   restore     (scripted board) a lost `log off`: repeated, the mode and m put back, the CSV written;
#               a capture with lost data lines says how many (exit 3)
#   interrupt   Ctrl-C / SIGTERM at several instants of a step and a log: mode and m back, the rows so
#               far written, logging off; Ctrl-C while flash asks for the bootloader: no upload
#   flash-check a HEX with a bad checksum, for another chip, or the bootloader: refused (exit 2), the
#               board not reset, avrdude not started; the port stays locked while avrdude runs
#   exclusive   a second psctl on the port: "port busy" (exit 3), the first's capture whole
#   manual      a pulled manual set (mode = manual, m) pushes back exactly, and an auto one from manual;
#               the pulled file's ranges; empty file and directory refused; m kept across a step;
#               log --every 2 times
set -euo pipefail
case_=$1 psctl=$2 pssim=$3 app=$4 boot=$5
work=$(mktemp -d)
link=$work/board
sim_pid=
stop_sim() {
    if [ -n "$sim_pid" ]; then kill "$sim_pid" 2>/dev/null || true; wait "$sim_pid" 2>/dev/null || true; fi
    sim_pid=
}
trap 'stop_sim; stop_fake; rm -rf "$work"' EXIT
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
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
# wait_for PID SECONDS: its exit status in $waited; fails (status 1, the process killed) if it runs longer
# (not in $(...): a subshell cannot wait for this shell's children)
waited=
wait_for() {
    for _ in $(seq $(( $2 * 10 ))); do kill -0 "$1" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$1" 2>/dev/null; then kill -KILL "$1"; wait "$1" 2>/dev/null; return 1; fi
    waited=0; wait "$1" || waited=$?
}
# consecutive CSV MIN_ROWS [STEP]: the capture's header, at least MIN_ROWS rows, n rising by STEP (no gaps)
consecutive() {
    head -1 "$1" | grep -q "^t_s,n,w_V,y_V,m_V,u_V,e_V,mode,sat$" || return 1
    awk -F, -v min="$2" -v step="${3:-1}" 'NR > 2 && $2 != p + step { bad = 1 } NR > 1 { p = $2; rows++ }
        END { exit bad || rows < min }' "$1"
}
fake_pid=
start_fake() {  # a scripted board (tests/sim/fake_board.sh) on $work/fake, its commands in $work/fake.log
    rm -f "$work/fake"
    socat PTY,link="$work/fake",raw,echo=0 EXEC:"bash $(dirname "$0")/fake_board.sh $1 $work/fake.log" &
    fake_pid=$!
    for _ in $(seq 50); do [ -e "$work/fake" ] && break; sleep 0.1; done
}
# wait_fake REGEX SECONDS: until the scripted board has got a command line matching REGEX (fails after SECONDS)
wait_fake() {
    local end=$(( SECONDS + $2 ))
    until grep -Eq "$1" "$work/fake.log" 2>/dev/null; do
        [ $SECONDS -lt $end ] || fail "the scripted board never got '$1' in $2 s: $(tr '\n' ' ' <"$work/fake.log")"
        sleep 0.05
    done
}
# answered_then COMMAND LINES SECONDS: until the scripted board has answered COMMAND and sent LINES data
# lines after it (fails after SECONDS)
answered_then() {
    local end=$(( SECONDS + $3 ))
    until awk -v c="$1" -v k="$2" '$0 == c { seen = 1; n = 0; next } seen && /^[0-9]+$/ { n++ } END { exit !(seen && n >= k) }' \
        "$work/fake.log.sent" 2>/dev/null; do
        [ $SECONDS -lt $end ] || fail "the scripted board never answered '$1' and sent $2 lines in $3 s: $(tr '\n' ' ' <"$work/fake.log")"
        sleep 0.05
    done
}
stop_fake() {
    if [ -n "$fake_pid" ]; then kill "$fake_pid" 2>/dev/null || true; wait "$fake_pid" 2>/dev/null || true; fi
    fake_pid=
}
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
    printf 'kr = 1\nti = 0.001\n' >"$work/refused.txt"
    rc=0; ps params push "$work/refused.txt" 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 1 ] || fail "refused: exit status $rc"
    grep -q "refused.txt:2: ti = 0.001: 'set ti 0.001': gain too high for fixed point" "$work/err.txt" ||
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
    timeout 60 avrdude -c arduino -p m88 -P "$link" -b 38400 -U eeprom:w:"$work/ee.hex":i >"$work/avrdude.log" 2>&1 ||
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
chatter)
    # a port that keeps talking without answering: the reply deadline holds whatever arrives
    for kind in chatter chatter-data; do
        start_fake "$kind"
        t0=$(now)
        rc=0; timeout 30 "$psctl" --port "$work/fake" --timeout 1 status 2>"$work/err.txt" || rc=$?
        took=$(since "$t0")
        stop_fake
        [ "$rc" -eq 3 ] || fail "$kind: exit status $rc after $took s (3 expected): $(cat "$work/err.txt")"
        awk -v t="$took" 'BEGIN { exit !(t <= 1 + 4) }' || fail "$kind: $took s for --timeout 1"
    done
    grep -q "no reply to 'version' within 1 s, only data lines" "$work/err.txt" || fail "message: $(cat "$work/err.txt")"
    start_fake chatter
    "$psctl" --port "$work/fake" --timeout 1 status 2>"$work/err.txt" || true
    grep -q "answers something else to 'version': 'chatter" "$work/err.txt" || fail "message: $(cat "$work/err.txt")"
    # SIGTERM acts like Ctrl-C at once, also while lines keep coming (a long --timeout)
    "$psctl" --port "$work/fake" --timeout 60 status 2>"$work/err.txt" &
    pid=$!
    sleep 1
    kill -TERM "$pid"
    wait_for "$pid" 5 || fail "SIGTERM on a talking link: still running 5 s later"
    rc=$waited
    [ "$rc" -eq 130 ] || fail "SIGTERM: exit status $rc: $(cat "$work/err.txt")"
    stop_fake
    # a board of another protocol: refused with a clear message
    start_fake old
    rc=0; timeout 30 "$psctl" --port "$work/fake" --timeout 1 status 2>"$work/err.txt" || rc=$?
    stop_fake
    [ "$rc" -eq 3 ] || fail "protocol 1: exit status $rc: $(cat "$work/err.txt")"
    grep -q "pscontrol 0.1.0 speaks protocol p1, this psctl knows only p3" "$work/err.txt" || fail "message: $(cat "$work/err.txt")"
    ;;
restore)
    # a board that loses the first `log off` (no reply, the data lines go on): psctl repeats it, and the
    # mode and m are put back whatever `log off` did
    start_fake deaf-log-off
    rc=0; timeout 30 "$psctl" --port "$work/fake" step --from 0.5 --to 3 --settle 0.5 --duration 1 --csv "$work/s.csv" \
        >"$work/out.txt" 2>&1 || rc=$?
    [ "$rc" -eq 0 ] || fail "step, a lost log off: exit status $rc: $(cat "$work/out.txt")"
    # (the reply owed to the first: psctl resyncs with `version` before the next command)
    tail -5 "$work/fake.log" | tr '\n' ' ' | grep -q "^log off version log off mode auto set m 0.000 $" ||
        fail "step did not restore after a lost log off: $(tr '\n' ' ' <"$work/fake.log")"
    stop_fake
    # the first `log off` answered after psctl gave up on it, and the board refusing `set m 0.000`: the late
    # reply is dropped (not taken for the repeated log off's, which would shift every reply after it and
    # leave the refusal unread), so psctl reports the refused restore
    start_fake late-log-off
    rc=0; timeout 30 "$psctl" --port "$work/fake" step --from 0.5 --to 3 --settle 0.5 --duration 1 --csv "$work/s.csv" \
        >"$work/out.txt" 2>&1 || rc=$?
    [ "$rc" -ne 0 ] || fail "step, a late log off and a refused set m: exit status 0: $(cat "$work/out.txt")"
    grep -q "'set m 0.000': out of range" "$work/out.txt" || fail "the refused restore: $(cat "$work/out.txt")"
    tail -5 "$work/fake.log" | tr '\n' ' ' | grep -q "^log off version log off mode auto set m 0.000 $" ||
        fail "step did not resync after a late log off: $(tr '\n' ' ' <"$work/fake.log")"
    [ "$(wc -l <"$work/s.csv")" -ge 10 ] || fail "step CSV: $(wc -l <"$work/s.csv") lines"
    stop_fake
    start_fake deaf-log-off
    rc=0; timeout 30 "$psctl" --port "$work/fake" log --duration 1 --csv "$work/l.csv" >"$work/out.txt" 2>&1 || rc=$?
    [ "$rc" -eq 0 ] || fail "log, a lost log off: exit status $rc: $(cat "$work/out.txt")"
    [ "$(grep -c "^log off$" "$work/fake.log")" -eq 2 ] || fail "log off not repeated: $(tr '\n' ' ' <"$work/fake.log")"
    [ "$(wc -l <"$work/l.csv")" -ge 9 ] || fail "log CSV: $(wc -l <"$work/l.csv") lines"
    stop_fake
    # a second Ctrl-C while the first one's restore waits for its replies (a slow line) does not cut it
    # short: log off, the mode and m all go out, and the rows so far are written
    start_fake slow
    "$psctl" --port "$work/fake" step --from 0.5 --to 3 --settle 0.5 --duration 5 --csv "$work/s2.csv" >"$work/out.txt" 2>&1 &
    pid=$!
    # the first Ctrl-C in the step's recording, once the step is answered and 10 lines (1.1 s of the 5 s)
    # followed (not at a fixed time, which under load can fall in the settling, whose rows are dropped,
    # or inside `set m 3.000`), the second while the restore waits for the slow reply to its `log off`
    answered_then "set m 3.000" 10 30
    kill -INT "$pid"
    wait_fake "^log off$" 15
    kill -INT "$pid" 2>/dev/null || true
    wait_for "$pid" 15 || fail "two Ctrl-C: still running 15 s later"
    rc=$waited
    stop_fake
    [ "$rc" -eq 130 ] || fail "two Ctrl-C: exit status $rc: $(cat "$work/out.txt")"
    tail -3 "$work/fake.log" | tr '\n' ' ' | grep -q "^log off mode auto set m 0.000 $" ||
        fail "two Ctrl-C: not restored: $(tr '\n' ' ' <"$work/fake.log")"
    consecutive "$work/s2.csv" 1 || fail "two Ctrl-C: the rows so far: $(cat "$work/out.txt")"
    # Ctrl-C half-way through a push: every value it set is put back (the board's last word on each
    # parameter is its value before the push)
    start_fake slow
    printf 'algo = euler-pi\nkr = 2\nti = 0.4\ntd = 0.1\ntv = 0.05\neps = 0.5\nw = 1\nm = 1\nwsrc = pot\n' >"$work/p.txt"
    "$psctl" --port "$work/fake" params push "$work/p.txt" >"$work/out.txt" 2>&1 &
    pid=$!
    wait_fake "^set kr 2.000$" 30  # half-way: once the push has set something (not at a fixed time)
    kill -INT "$pid"
    wait_for "$pid" 10 || fail "push: still running 10 s after Ctrl-C"
    rc=$waited
    stop_fake
    [ "$rc" -eq 130 ] || fail "push, Ctrl-C: exit status $rc: $(cat "$work/out.txt")"
    grep -q "^set kr 2.000$" "$work/fake.log" || fail "Ctrl-C came before the push began: $(tr '\n' ' ' <"$work/fake.log")"
    awk -v before="algo=ps kr=1.000 ti=0.500 td=0.000 tv=0.110 eps=1.000 w=0.000 m=0.000 wsrc=uart" '
        BEGIN { n = split(before, a, " "); for (i = 1; i <= n; i++) { split(a[i], kv, "="); b[kv[1]] = kv[2] } }
        $1 == "set" { v[$2] = $3 }
        END { for (k in v) if (v[k] != b[k]) { print k " left at " v[k]; bad = 1 } exit bad }' "$work/fake.log" ||
        fail "push, Ctrl-C: not put back ($(tr '\n' ' ' <"$work/fake.log"))"
    # data lines lost on the way (n jumps): the capture is written, and says so
    start_fake gaps
    rc=0; timeout 30 "$psctl" --port "$work/fake" log --duration 3 --csv "$work/g.csv" >"$work/out.txt" 2>&1 || rc=$?
    stop_fake
    [ "$rc" -eq 3 ] || fail "a capture with gaps: exit status $rc: $(cat "$work/out.txt")"
    grep -Eq "g.csv: [0-9]+ of [0-9]+ samples missing" "$work/out.txt" || fail "message: $(cat "$work/out.txt")"
    [ "$(wc -l <"$work/g.csv")" -ge 10 ] || fail "the capture with gaps was not written"
    ;;
interrupt)
    start_sim --firmware "$app"
    # Ctrl-C or SIGTERM at several instants of a step's recording phase (settle 0.5 s, 0.5 s before the
    # step, 5 s after): the mode and m back as they were, the CSV with the rows so far
    ps set m 1.234 >/dev/null
    for at in INT:2.5 TERM:3.2 INT:4.0 TERM:5.0; do
        sig=${at%:*} t=${at#*:}
        rm -f "$work/s.csv"
        "$psctl" --port "$link" step --from 0.5 --to 3 --settle 0.5 --duration 5 --csv "$work/s.csv" >"$work/out.txt" 2>&1 &
        pid=$!
        sleep "$t"
        kill -"$sig" "$pid"
        wait_for "$pid" 15 || fail "SIG$sig at $t s: psctl still running 15 s later"
        rc=$waited
        [ "$rc" -eq 130 ] || fail "SIG$sig at $t s: exit status $rc: $(cat "$work/out.txt")"
        [ "$(ps get mode)" = "mode=auto" ] || fail "SIG$sig at $t s: $(ps get mode): $(cat "$work/out.txt")"
        [ "$(ps get m)" = "m=1.234" ] || fail "SIG$sig at $t s: $(ps get m) (1.234 before the step)"
        [ -f "$work/s.csv" ] || fail "SIG$sig at $t s: no CSV: $(cat "$work/out.txt")"
        consecutive "$work/s.csv" 1 || fail "SIG$sig at $t s: the CSV's rows: $(cat "$work/s.csv")"
    done
    # from manual mode: back to manual with the same output
    ps mode manual >/dev/null && ps set m 2 >/dev/null
    "$psctl" --port "$link" step --from 0.5 --to 3 --settle 0.5 --duration 5 --csv "$work/s.csv" >"$work/out.txt" 2>&1 &
    pid=$!
    sleep 3
    kill -INT "$pid"
    wait_for "$pid" 15 || fail "manual: psctl still running 15 s after Ctrl-C"
    rc=$waited
    [ "$rc" -eq 130 ] && [ "$(ps get mode)" = "mode=manual" ] && [ "$(ps get m)" = "m=2.000" ] ||
        fail "manual: $rc $(ps get mode) $(ps get m)"
    consecutive "$work/s.csv" 1 || fail "manual: the CSV's rows"
    ps mode auto >/dev/null
    # Ctrl-C or SIGTERM during a log: the capture so far, and the board no longer logging
    for at in INT:1.5 TERM:2.5 INT:3.5; do
        sig=${at%:*} t=${at#*:}
        rm -f "$work/l.csv"
        "$psctl" --port "$link" log --duration 60 --csv "$work/l.csv" >"$work/out.txt" 2>&1 &
        pid=$!
        sleep "$t"
        kill -"$sig" "$pid"
        wait_for "$pid" 10 || fail "log, SIG$sig at $t s: still running 10 s later"
        rc=$waited
        [ "$rc" -eq 130 ] || fail "log, SIG$sig at $t s: exit status $rc: $(cat "$work/out.txt")"
        consecutive "$work/l.csv" 5 || fail "log, SIG$sig at $t s: the capture: $(cat "$work/out.txt")"
        quiet=$( (sleep 1) | timeout 5 socat - "$link",raw,echo=0 | grep -c "^n:" || true)
        [ "$quiet" -eq 0 ] || fail "log, SIG$sig at $t s: the board still sends data lines ($quiet in 1 s)"
    done
    stop_sim
    # Ctrl-C while flash waits for the application's answer: no upload starts
    socat PTY,link="$work/silent",raw,echo=0 EXEC:"sleep 20" &
    silent_pid=$!
    for _ in $(seq 50); do [ -e "$work/silent" ] && break; sleep 0.1; done
    printf '#!/bin/sh\ntouch "%s"\n' "$work/avrdude-ran" >"$work/avrdude" && chmod +x "$work/avrdude"
    "$psctl" --port "$work/silent" flash "$app" --avrdude "$work/avrdude" >"$work/out.txt" 2>&1 &
    pid=$!
    sleep 0.5
    kill -INT "$pid"
    wait_for "$pid" 5 || fail "flash: still running 5 s after Ctrl-C"
    rc=$waited
    kill "$silent_pid" 2>/dev/null || true
    [ "$rc" -eq 130 ] || fail "flash, Ctrl-C: exit status $rc: $(cat "$work/out.txt")"
    [ ! -e "$work/avrdude-ran" ] || fail "flash started avrdude after Ctrl-C: $(cat "$work/out.txt")"
    ;;
exclusive)
    start_sim --firmware "$app"
    # one client at a time: a second psctl is told the port is busy, and the first's capture is whole
    "$psctl" --port "$link" log --duration 4 --csv "$work/l.csv" >"$work/out.txt" 2>&1 &
    pid=$!
    sleep 1.5
    rc=0; ps status >"$work/second.txt" 2>&1 || rc=$?
    [ "$rc" -eq 3 ] && grep -q "port busy" "$work/second.txt" || fail "a second psctl: exit status $rc: $(cat "$work/second.txt")"
    wait_for "$pid" 30 || fail "the log did not end"
    rc=$waited
    [ "$rc" -eq 0 ] || fail "the first psctl's log: exit status $rc: $(cat "$work/out.txt")"
    consecutive "$work/l.csv" 30 || fail "the first psctl's capture: $(cat "$work/out.txt")"
    ps status >/dev/null || fail "the port stayed busy after the first psctl ended"
    ;;
manual)
    start_sim --firmware "$app"
    # a pulled manual set pushes back exactly: mode = manual and its m
    ps params pull "$work/a.txt"
    grep -q "^kr = 1.000 .*(0.000 .. 30.000)$" "$work/a.txt" || fail "no range in the pulled file: $(cat "$work/a.txt")"
    sed -e 's/^mode = [a-z]*/mode = manual/' -e 's/^m = [0-9.]*/m = 2.000/' "$work/a.txt" >"$work/b.txt"
    ps params push "$work/b.txt" >"$work/out.txt" 2>&1 || fail "push of a manual set: $(cat "$work/out.txt")"
    ps params pull "$work/c.txt"
    diff <(values "$work/b.txt") <(values "$work/c.txt") || fail "the manual set did not push back exactly"
    # and back to the auto set with its own m, from manual
    sed -e 's/^m = [0-9.]*/m = 1.500/' "$work/a.txt" >"$work/d.txt"
    ps params push "$work/d.txt" >"$work/out.txt" 2>&1 || fail "push of the auto set: $(cat "$work/out.txt")"
    ps params pull "$work/e.txt"
    diff <(values "$work/d.txt") <(values "$work/e.txt") || fail "the auto set did not push back exactly"
    # an empty file, a directory: refused, exit status 2, nothing changed
    : >"$work/empty.txt"
    for f in "$work/empty.txt" "$work"; do
        rc=0; ps params push "$f" 2>"$work/err.txt" || rc=$?
        [ "$rc" -eq 2 ] || fail "push $f: exit status $rc: $(cat "$work/err.txt")"
    done
    # a step in auto mode leaves m as it was
    ps step --from 0.5 --to 3 --settle 0.5 --duration 1 --csv "$work/s.csv" >/dev/null
    [ "$(ps get mode)" = "mode=auto" ] && [ "$(ps get m)" = "m=1.500" ] || fail "after a step: $(ps get mode) $(ps get m)"
    # log --every 2: t_s follows the board's time, n * T_v
    ps log --duration 2 --every 2 --csv "$work/e2.csv" >/dev/null
    awk -F, 'NR == 3 { d = $1 } END { exit !(d > 0.21 && d < 0.23) }' "$work/e2.csv" ||
        fail "log --every 2: $(head -4 "$work/e2.csv")"
    consecutive "$work/e2.csv" 8 2 || fail "log --every 2: the capture"
    ;;
flash-check)
    start_sim --firmware "$app" --bootloader "$boot"
    sleep 1.5  # the bootloader's listening after power-on
    ps status >/dev/null
    printf '#!/bin/sh\ntouch "%s"\n' "$work/avrdude-ran" >"$work/avrdude" && chmod +x "$work/avrdude"
    # a HEX with a bad checksum, one for the wrong chip, an unknown part: refused before the reset
    line=$(sed -n 3p "$app") && byte=$(printf %02X $(( 0x${line:9:2} ^ 1 )))  # one data bit flipped
    sed "3s/^.\{9\}../${line:0:9}$byte/" "$app" >"$work/bad.hex"
    for args in "$work/bad.hex" "$app --part m168" "$boot" "$app --part m2560"; do
        rc=0; ps flash $args --avrdude "$work/avrdude" >"$work/out.txt" 2>&1 || rc=$?
        [ "$rc" -eq 2 ] || fail "flash $args: exit status $rc: $(cat "$work/out.txt")"
        [ ! -e "$work/avrdude-ran" ] || fail "flash $args started avrdude"
        # still the application, at once: it was not reset into the bootloader (which listens 8 s)
        ps --timeout 1 status >/dev/null 2>&1 || fail "flash $args reset the board: $(cat "$work/out.txt")"
    done
    # an image that is right for the --part chip, but the board says it is another chip (`version`)
    other=$(dirname "$app")/pscontrol-atmega168.hex
    rc=0; ps flash "$other" --part m168 --avrdude "$work/avrdude" >"$work/out.txt" 2>&1 || rc=$?
    [ "$rc" -eq 2 ] || fail "flash for the m168 to an atmega88 board: exit status $rc: $(cat "$work/out.txt")"
    grep -q "\-\-part m168 is the atmega168, but the board on .* is an atmega88" "$work/out.txt" || fail "message: $(cat "$work/out.txt")"
    [ ! -e "$work/avrdude-ran" ] || fail "flash for another chip started avrdude"
    ps --timeout 1 status >/dev/null 2>&1 || fail "flash for another chip reset the board: $(cat "$work/out.txt")"
    ps flash "$work/bad.hex" >"$work/out.txt" 2>&1 || true
    grep -q "bad.hex:3: bad checksum" "$work/out.txt" || fail "message for the bad checksum: $(cat "$work/out.txt")"
    # while avrdude runs, the port stays psctl's: a psctl started by the "avrdude" is told it is busy
    printf '#!/bin/sh\n"%s" --port "%s" status >"%s" 2>&1\nexit 0\n' "$psctl" "$link" "$work/during.txt" >"$work/avrdude-probe"
    chmod +x "$work/avrdude-probe"
    ps flash "$app" --avrdude "$work/avrdude-probe" >"$work/out.txt" 2>&1 || fail "flash, probe: $(cat "$work/out.txt")"
    grep -q "entered its bootloader" "$work/out.txt" || fail "flash, probe: $(cat "$work/out.txt")"
    grep -q "port busy" "$work/during.txt" || fail "the port was free during the upload: $(cat "$work/during.txt")"
    ;;
*) echo "unknown case $case_"; exit 2 ;;
esac
echo "PASS $case_"
