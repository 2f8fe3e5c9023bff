#!/usr/bin/env bash
# A scripted stand-in for a board, on the far end of a socat pty, for the link faults pssim cannot make:
# it answers psctl's commands like the firmware, writes every command it got into LOG, and misbehaves
# as told.
# Usage (socat ... EXEC:"bash fake_board.sh BEHAVIOUR LOG"):
#   deaf-log-off  the first `log off` is lost (no reply, the data lines go on); the rest answered
#   late-log-off  the first `log off` answered 2.6 s late (after psctl's 2 s timeout), and `set m 0.000`
#                 refused (err 2): a late reply must not be taken for a later command's
#   gaps          data lines with the sample index jumping (3 lines lost after every 10th)
#   chatter       a line of text every 50 ms, whatever was asked; no replies
#   chatter-data  a data line every 50 ms, whatever was asked; no replies
#   slow          every reply 0.3 s late (a busy line), so that a signal can land inside a sequence
#   old           a firmware of protocol 1 (its `version` names no protocol)
# LOG.sent: what it did, for a test to wait on: the n of every data line sent, every command answered.
set -u
behaviour=$1 log=$2
: >"$log"
: >"$log.sent"
n=100 logging=0 lost_log_off=0 mode=auto m=0.000 pending=
data_line() { echo "n:$n,w:1000,y:1000,m:1000,e:0,mode:1,sat:0"; echo "$n" >>"$log.sent"; }
while :; do
    case $behaviour in
    chatter) echo "chatter $n"; n=$((n + 1)); sleep 0.05; continue ;;
    chatter-data) data_line; n=$((n + 1)); sleep 0.05; continue ;;
    esac
    # a sample period without a whole command. Under load a timeout can fall inside a line: bash keeps
    # the part that arrived in `chunk`, and it is the start of the next line, not a line of its own.
    if ! IFS= read -r -t 0.11 chunk; then
        pending+=$chunk
        if [ "$logging" = 1 ]; then
            data_line
            n=$((n + 1))
            if [ "$behaviour" = gaps ] && [ $((n % 10)) = 0 ]; then n=$((n + 3)); fi
        fi
        continue
    fi
    line=$pending$chunk pending=
    line=${line%$'\r'}
    [ -n "$line" ] || continue
    echo "$line" >>"$log"
    if [ "$behaviour" = slow ]; then sleep 0.3; fi
    case $line in
    version) if [ "$behaviour" = old ]; then echo "ok pscontrol 0.1.0"; else echo "ok pscontrol 0.3.0 p3 atmega88"; fi ;;
    get) echo "ok algo=ps mode=$mode kr=1.000 ti=0.500 td=0.000 tv=0.110 eps=1.000 w=0.000 m=$m wsrc=uart" ;;
    "get tv") echo "ok tv=0.110" ;;
    "get eps") echo "ok eps=1.000" ;;
    "get mode") echo "ok mode=$mode" ;;
    "get m") echo "ok m=$m" ;;
    "log on") logging=1; echo "ok log every=1" ;;
    "log off")
        if [ "$behaviour" = deaf-log-off ] && [ "$lost_log_off" = 0 ]; then lost_log_off=1; continue; fi
        if [ "$behaviour" = late-log-off ] && [ "$lost_log_off" = 0 ]; then lost_log_off=1; sleep 2.6; fi
        logging=0; echo "ok log every=0" ;;
    "mode "*) mode=${line#mode }; echo "ok mode=$mode" ;;
    "set m 0.000") if [ "$behaviour" = late-log-off ]; then echo "err 2"; else m=0.000; echo "ok m=$m"; fi ;;
    "set m "*) m=${line#set m }; echo "ok m=$m" ;;
    "set "*) echo "ok ${line#set }" ;;
    *) echo "err 4" ;;  # unknown command
    esac
    echo "$line" >>"$log.sent"
done
