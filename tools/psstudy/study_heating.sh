#!/usr/bin/env bash
# The heating study (docs/heating.md) from the built images, in three steps:
#   1. identification as a user would: psctl step 20 % -> 60 % duty on the simulated heater, psctl tune
#      --model fopdt --ts 4.4 (identify_heater.sh: K, L, T within 5 %, Table 1 and Table 2 printed)
#   2. the PS proposal: psctl tune again with T_w = 3 L (Chamraz's inverse dynamics needs T_w > L on a
#      plant with dead time: 3 L gives about 66 degrees of phase margin with the sampling's T_s / 2)
#   3. psstudy heating: every law through the three 17-minute tests (and, in full, the plant variants and
#      the bilinear laws' limits), tables and plots into OUT
# Usage: study_heating.sh BIN_DIR FW_DIR OUT [--reduced] [--reuse-identification]
#   --reduced: CTest's version (nominal plant, determinism and settling checked)
#   --reuse-identification: step 1's outputs are already in OUT (CTest: the psctl_identify_heater test)
set -euo pipefail
bin=$1 fw=$2 out=$3
shift 3
reduced="" reuse=""
for a in "$@"; do
    case "$a" in
        --reduced) reduced=--reduced ;;
        --reuse-identification) reuse=1 ;;
        *) echo "study_heating.sh: unknown option $a" >&2; exit 2 ;;
    esac
done
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
if [ -z "$reuse" ]; then
    echo "== 1. identification: psctl step 1 V -> 3 V (20 % -> 60 % duty) on pssim --plant heater, psctl tune"
    bash "$here/identify_heater.sh" "$bin/psctl" "$bin/pssim" "$fw/pscontrol.hex" "$out"
fi
for f in step.csv tune.json tune.txt; do
    [ -s "$out/$f" ] || { echo "study_heating.sh: $out/$f is missing (the identification did not run)" >&2; exit 1; }
done
l=$(sed -n 's/^ *"l_s": \([-0-9.e+]*\),*$/\1/p' "$out/tune.json" | head -1)
tw=$(awk -v l="$l" 'BEGIN { printf "%.3f", 3 * l }')
echo "== 2. the PS: psctl tune --tw $tw (3 L)"
"$bin/psctl" tune --csv "$out/step.csv" --model fopdt --tw "$tw" --json >"$out/tune-ps.json"
echo "== 3. psstudy heating $reduced"
"$bin/psstudy" heating --tune "$out/tune.json" --tune-ps "$out/tune-ps.json" --tune-text "$out/tune.txt" \
    --pssim "$bin/pssim" --firmware "$fw/pscontrol.elf" --out "$out" $reduced
