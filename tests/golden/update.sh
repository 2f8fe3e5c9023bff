#!/usr/bin/env bash
# Re-records every golden trace of manifest.txt and the budget table (./run golden-update), and says per
# file what changed, so that a reviewer sees it in the commit:
#   fig12-eps1.golden   unchanged
#   fig13.golden        changed: 3 events differ (old 412, new 413 lines)
# "events differ": the event lines diff(1) reports as changed, added or removed (a changed hunk counts
# the larger of its sides). Usage: update.sh BUILD_DIR AVR_SIZE
set -euo pipefail
build=$(cd "$1" && pwd) avr_size=$2
cd "$(dirname "$0")"
changed=0
while read -r name driver args; do
    case "$name" in ''|'#'*) continue ;; esac
    new="$name.golden.new"
    # shellcheck disable=SC2086  # the manifest's ARGS are words
    if ! "$build/bin/$driver" --golden "$new" ${args//@FW@/$build/fw} < /dev/null > "$name.log" 2>&1; then
        echo "golden-update: $name: the recording failed (tests/golden/$name.log):" >&2
        tail -5 "$name.log" >&2
        rm -f "$new"
        exit 1
    fi
    rm -f "$name.log"
    old="$name.golden"
    if [ -f "$old" ] && cmp -s "$old" "$new"; then
        printf '  %-24s unchanged\n' "$old"
        rm "$new"
        continue
    fi
    events() { grep '^[0-9]' "$1" || true; }
    if [ -f "$old" ]; then
        n=$({ diff <(events "$old") <(events "$new") || true; } | awk '
            /^[0-9]/ { split($0, s, /[acd]/); o = split(s[1], a, ","); k = split(s[2], b, ",")
                       no = (o == 2 ? a[2] - a[1] + 1 : 1); nn = (k == 2 ? b[2] - b[1] + 1 : 1)
                       if ($0 ~ /a/) n += nn; else if ($0 ~ /d/) n += no; else n += (no > nn ? no : nn) }
            END { print n + 0 }')
        if [ "$n" -eq 0 ]; then how="header changed"; else how="$n events differ"; fi
        printf '  %-24s changed: %s (old %d, new %d lines)\n' "$old" "$how" "$(wc -l < "$old")" "$(wc -l < "$new")"
    else
        printf '  %-24s new: %d lines\n' "$old" "$(wc -l < "$new")"
    fi
    mv "$new" "$old"
    changed=$((changed + 1))
done < manifest.txt
old_budgets=$(cat budgets.txt 2>/dev/null || true)
bash budgets.sh update "$build" budgets.txt "$avr_size" > /dev/null
if [ "$old_budgets" = "$(cat budgets.txt)" ]; then
    printf '  %-24s unchanged\n' budgets.txt
else
    printf '  %-24s changed:\n' budgets.txt
    diff <(echo "$old_budgets" | grep -v '^#') <(grep -v '^#' budgets.txt) | sed -n 's/^[<>]/    &/p' || true
    changed=$((changed + 1))
fi
echo "golden-update: $changed file(s) changed; review them with git diff tests/golden/"
