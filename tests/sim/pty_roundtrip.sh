#!/usr/bin/env bash
# UART round trip through the pseudo-terminal with a real client (socat). Usage: pty_roundtrip.sh PSSIM IMAGE
set -euo pipefail
pssim=$1 image=$2
link=/tmp/pssim-pty-test-$$
log=$(mktemp)
"$pssim" --firmware "$image" --pty "$link" --duration 30 >"$log" 2>&1 &
sim=$!
trap 'kill $sim 2>/dev/null || true; wait $sim 2>/dev/null || true; rm -f "$log" "$link"' EXIT
for _ in $(seq 100); do [ -e "$link" ] && break; sleep 0.1; done
[ -e "$link" ] || { echo "no pty link"; cat "$log"; exit 1; }
grep -q "UART0 on /dev/pts/" "$log" || { echo "pssim did not print the pty"; cat "$log"; exit 1; }
reply=$( (sleep 0.3; printf 'echo through a pty\n'; sleep 1.5) | timeout 10 socat - "$link",raw,echo=0 | tr -d '\r')
echo "socat got: $reply"
grep -q "ok THROUGH A PTY" <<<"$reply"
