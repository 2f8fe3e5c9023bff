#!/usr/bin/env bash
# The real avrdude (Debian's 7.1, -c arduino) against psboot in pssim over the pseudo-terminal, in real time.
# Usage: avrdude_upload.sh CASE PSSIM BOOT_HEX APP_HEX [MCU]
#   MCU: atmega88 (default, the product), atmega168 or atmega328p: the device pssim simulates and
#               avrdude's -p (m88, m168, m328p);
#               BOOT_HEX and APP_HEX must be built for it (psboot-<mcu>.hex, pscontrol-<mcu>.hex)
#   fresh       empty flash: upload + verify, the application then holds the closed loop; EEPROM write and
#               read-back; the signature
#   running     the application runs: upload without a reset (its STK500 sync detector)
#   interrupted avrdude killed mid-upload: the bootloader stays, a second upload succeeds and starts
#   bootsection a HEX with bytes in the boot section: refused, the bootloader intact afterwards
#   truncated   the first half of APP_HEX's lines (no EOF record): written and verified by avrdude, refused by psboot at
#               the end (its descriptor), which stays listening; the whole image afterwards starts
#   holed       APP_HEX without the records of one flash page (64 B, 128 B on the larger parts): avrdude skips that page, psboot refuses
set -euo pipefail
case_=$1 pssim=$2 boot=$3 app=$4 mcu=${5:-atmega88}
# avrdude's part, the signature psboot must answer, the boot section's start and the page size (datasheet)
case $mcu in
atmega88) part=m88 signature=0x1e930a boot_start=0x1C00 page=64 ;;
atmega168) part=m168 signature=0x1e9406 boot_start=0x3C00 page=128 ;;
atmega328p) part=m328p signature=0x1e950f boot_start=0x7C00 page=128 ;;
*) echo "unknown MCU $mcu"; exit 2 ;;
esac
work=$(mktemp -d)
link=$work/board
sim_pid=
cleanup() {
    [ -n "$sim_pid" ] && kill "$sim_pid" 2>/dev/null || true
    [ -n "$sim_pid" ] && wait "$sim_pid" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT

# pssim with the bootloader (and the application preloaded if given), -v: every line the firmware sends
start_sim() {
    local firmware=$1
    "$pssim" --mcu "$mcu" --firmware "$firmware" --bootloader "$boot" --pty "$link" --duration 120 -v >"$work/sim.log" 2>&1 &
    sim_pid=$!
    for _ in $(seq 100); do [ -e "$link" ] && break; sleep 0.1; done
    [ -e "$link" ] || { echo "no pty link"; cat "$work/sim.log"; exit 1; }
}
avrdude_() {  # avrdude never gives up on a dead pty (docs/simulation.md): always under timeout
    timeout 60 avrdude -c arduino -p "$part" -P "$link" -b 38400 "$@" 2>&1 | grep -v TIOCMGET | tee -a "$work/avrdude.log"
    return "${PIPESTATUS[0]}"
}
# The application runs if it answers `status` (the bootloader answers text with STK500 NOSYNC bytes). Its
# greeting is no proof: the same text is in the flash that avrdude reads back.
app_running() { ask status | grep -q "^ok mode="; }
wait_app() {  # $1: seconds
    local end=$(( SECONDS + $1 ))
    while [ $SECONDS -lt $end ]; do app_running && return 0; done
    echo "FAIL: the application does not answer"; tail -c 600 "$work/sim.log"; return 1
}
hex_line() {  # an Intel HEX data record: hex_line ADDRESS BYTE... (hex)
    local addr=$1; shift
    local sum=$(( $# + 0x${addr:0:2} + 0x${addr:2:2} )) data=""
    for b in "$@"; do sum=$(( sum + 0x$b )); data+=$b; done
    printf ':%02X%s00%s%02X\n' $# "$addr" "$data" $(( (256 - sum % 256) % 256 ))
}
# psboot answers: avrdude reads the signature (after app_running said no application runs, so that this
# is not the application resetting into the bootloader)
bootloader_answers() { avrdude_ 2>&1 | grep -q "device signature = $signature"; }
# An upload that psboot must refuse at its end: avrdude writes and verifies it (its exit status is 0:
# it ignores the answer to leaving programming mode) and prints psboot's FAILED; the board stays in
# psboot; the whole image afterwards is accepted and starts.
refused_upload() {  # $1: the .hex
    avrdude_ -U flash:w:"$1":i || true
    grep -q "bytes of flash verified" "$work/avrdude.log" || { echo "FAIL: not written and verified"; exit 1; }
    grep -q "response=0x11" "$work/avrdude.log" || { echo "FAIL: psboot did not refuse it (no FAILED at the end)"; exit 1; }
    sleep 2
    if app_running; then echo "FAIL: an application started"; exit 1; fi
    bootloader_answers || { echo "FAIL: the bootloader does not answer"; tail -c 600 "$work/sim.log"; exit 1; }
    : >"$work/avrdude.log"
    avrdude_ -U flash:w:"$app":i
    grep -q "bytes of flash verified" "$work/avrdude.log" || { echo "FAIL: the whole image not verified"; exit 1; }
    if grep -q "response=0x11" "$work/avrdude.log"; then echo "FAIL: the whole image was refused"; exit 1; fi
    wait_app 5
}
ask() {  # one command line to the application, its reply lines on stdout
    (sleep 0.2; printf '%s\n' "$1"; sleep "${2:-0.5}") | timeout 10 socat - "$link",raw,echo=0 | tr -d '\r'
}

case $case_ in
fresh)
    start_sim none
    avrdude_ -U flash:w:"$app":i
    grep -q "bytes of flash verified" "$work/avrdude.log" || { echo "FAIL: not verified"; exit 1; }
    grep -q "device signature = $signature" "$work/avrdude.log" || { echo "FAIL: signature"; exit 1; }
    wait_app 5
    # the closed loop: the RC follows a 2.5 V setpoint
    ask "set w 2.5" >/dev/null
    sleep 3
    status=$(ask status)
    echo "status: $status"
    y=$(sed -n 's/.* y=\([0-9]*\).*/\1/p' <<<"$status")
    [ -n "$y" ] && [ "$y" -ge 2450 ] && [ "$y" -le 2550 ] || { echo "FAIL: y=$y mV, wanted 2500 +- 50"; exit 1; }
    # EEPROM through the bootloader: the application's `boot`, then avrdude writes and reads back
    { hex_line 00F0 DE AD BE EF; echo ":00000001FF"; } >"$work/ee.hex"
    ask boot 0.2 | grep -q "ok boot" || { echo "FAIL: no 'ok boot'"; exit 1; }
    avrdude_ -U eeprom:w:"$work/ee.hex":i -U eeprom:r:"$work/ee-back.hex":i
    grep -q "bytes of eeprom verified" "$work/avrdude.log" || { echo "FAIL: EEPROM not verified"; exit 1; }
    grep -qi "DEADBEEF" "$work/ee-back.hex" || { echo "FAIL: EEPROM read-back"; cat "$work/ee-back.hex"; exit 1; }
    wait_app 5
    ;;
running)
    start_sim "$app"
    sleep 1.5
    wait_app 5  # after the 1 s listening
    avrdude_ -U flash:w:"$app":i
    grep -q "bytes of flash verified" "$work/avrdude.log" || { echo "FAIL: not verified"; exit 1; }
    wait_app 5
    ask events 1 | grep -Eq "^ev [0-9]+ [0-9]+ 17 " || { echo "FAIL: no 'upgraded' event (kind 17)"; exit 1; }
    ;;
interrupted)
    start_sim none
    # killed once it is seen writing, a fifth of the image written (its progress bar: 10 of 50 '#'), not
    # at a fixed time: under load the sync alone can take seconds (avrdude retries it)
    # An avrdude that gives up in its STK500 sync (under load its drain can miss psboot's late answers to
    # the first syncs, which then misalign the next: "expects OK byte 0x10 but got 0x14", "initialization
    # failed") is run again, as its user would; at most 3 times.
    for attempt in 1 2 3; do
        avrdude -c arduino -p "$part" -P "$link" -b 38400 -U flash:w:"$app":i >"$work/killed.log" 2>&1 &
        dude_pid=$! end=$(( SECONDS + 60 ))  # avrdude never gives up on a dead pty: a deadline of its own
        while kill -0 "$dude_pid" 2>/dev/null; do
            if grep -q "Writing | ##########" "$work/killed.log" || [ $SECONDS -ge $end ]; then kill -KILL "$dude_pid" 2>/dev/null || true; break; fi
            sleep 0.02
        done
        wait "$dude_pid" 2>/dev/null || true
        grep -q "initialization failed" "$work/killed.log" && ! grep -q "Writing" "$work/killed.log" || break
        echo "avrdude attempt $attempt: no sync"; grep -v TIOCMGET "$work/killed.log" | grep error
        sleep 1
    done
    grep -q "Writing | ##########" "$work/killed.log" || { echo "FAIL: avrdude was not writing when it was killed"; cat "$work/killed.log"; exit 1; }
    if grep -q "bytes of flash written" "$work/killed.log"; then echo "FAIL: the upload finished before the kill"; exit 1; fi
    sleep 3  # the bootloader's listening would have timed out by now
    if app_running; then echo "FAIL: a partial application started"; exit 1; fi
    avrdude_ -U flash:w:"$app":i
    grep -q "bytes of flash verified" "$work/avrdude.log" || { echo "FAIL: second upload not verified"; exit 1; }
    wait_app 5
    ;;
bootsection)
    start_sim none
    avrdude_ -U flash:r:"$work/before.hex":i >/dev/null || true
    { hex_line "$(printf %04X $boot_start)" 01 02 03 04 05 06 07 08 09 0A 0B 0C 0D 0E 0F 10; echo ":00000001FF"; } >"$work/boot.hex"
    if avrdude_ -D -U flash:w:"$work/boot.hex":i; then echo "FAIL: avrdude reported success"; exit 1; fi
    avrdude_ -U flash:r:"$work/after.hex":i >/dev/null
    cmp "$work/before.hex" "$work/after.hex" || { echo "FAIL: the flash changed"; exit 1; }
    # and the boot section read back through the bootloader is the bootloader image
    avr-objcopy -I ihex -O binary "$work/after.hex" "$work/after.bin"
    avr-objcopy -I ihex -O binary "$boot" "$work/boot.bin"
    cmp -n "$(stat -c %s "$work/boot.bin")" "$work/boot.bin" <(tail -c +$(( boot_start + 1 )) "$work/after.bin") ||
        { echo "FAIL: the boot section differs from $boot"; exit 1; }
    ;;
truncated)
    start_sim none
    head -n $(( $(wc -l <"$app") / 2 )) "$app" >"$work/truncated.hex"
    refused_upload "$work/truncated.hex"
    ;;
holed)
    start_sim none
    # without the data records of the page at 0x0800 (records of 16 bytes from 0: page / 16 of them)
    # (four upper-case hex digits compare as strings; no extended-address records below 64 KB)
    from=0800 to=$(printf %04X $(( 0x0800 + page )))
    awk -v from=$from -v to="$to" '!(substr($0, 8, 2) == "00" && substr($0, 4, 4) >= from && substr($0, 4, 4) < to)' "$app" >"$work/holed.hex"
    [ $(( $(wc -l <"$app") - $(wc -l <"$work/holed.hex") )) -eq $(( page / 16 )) ] || { echo "FAIL: the hole is not one page"; exit 1; }
    refused_upload "$work/holed.hex"
    ;;
*) echo "unknown case $case_"; exit 2 ;;
esac
echo "PASS $case_"
