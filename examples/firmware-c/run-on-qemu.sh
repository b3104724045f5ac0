#!/usr/bin/env bash
# Runs the paper's fuzzy system (models/paper-fuzzy-pid.fcl) on an emulated Cortex-M4F.
#
#   run-on-qemu.sh [--float f32|q15|q16.16|f64] [--strategy exact|table] [--grid N]
#                  [--form plain|cell-plan|unroll] POINTS.csv
#
# Generates the controller with `fcl compile --target c` (see build.sh for which fcl),
# builds the firmware for Cortex-M4F hard float (-mcpu=cortex-m4 -mfpu=fpv4-sp-d16
# -mfloat-abi=hard, default --float f32), runs it in `qemu-system-arm -M mps2-an386` with
# semihosting, and prints on stdout one CSV row `e,ec,dKp,dKi,dKd` (header first) per
# point of POINTS.csv: the firmware reads the file itself through semihosting. POINTS.csv
# holds `e,ec` rows of real numbers, with an optional header line. The model is $MODEL as
# in build.sh (default models/paper-fuzzy-pid.fcl; models/paper-fuzzy-pid-exact.fcl for
# the analytic centroid, in every --float).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

build_args=() points=""
while [ $# -gt 0 ]; do
    case "$1" in
        --float | --strategy | --grid | --form) build_args+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
        -h | --help) awk 'NR > 1 && !/^#/ { exit } NR > 1' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        -*) echo "run-on-qemu.sh: unknown option $1" >&2; exit 2 ;;
        *) points=$1; shift ;;
    esac
done
[ -n "$points" ] || { echo "run-on-qemu.sh: usage: run-on-qemu.sh [--float T] POINTS.csv" >&2; exit 2; }
[ -r "$points" ] || { echo "run-on-qemu.sh: cannot read $points" >&2; exit 1; }
command -v qemu-system-arm >/dev/null || {
    echo "run-on-qemu.sh: qemu-system-arm is missing (apt-get install qemu-system-arm)" >&2
    exit 1
}

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$here/build.sh" "${build_args[@]}" "$work" >&2
cp "$points" "$work/points.csv"
# Semihosting opens points.csv relative to qemu's working directory.
cd "$work"
timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -kernel firmware.elf
