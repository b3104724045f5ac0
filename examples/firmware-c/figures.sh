#!/usr/bin/env bash
# Regenerates the Cortex-M4F figures of docs/backends.md ("C on a Cortex-M4F"): for each
# number type and strategy of the paper's controller, at -O2 and -Os, prints one Markdown
# table row with
#   flash      text + rodata of the generated object (arm-none-eabi-size, Berkeley text)
#   RAM        data + bss of the generated object
#   linked     text of corner_gains_evaluate linked alone with --gc-sections against
#              newlib and libgcc (what the evaluation pulls in: memset, the soft double
#              routines for f64, 64-bit division for fixed point; not the name arrays
#              and conversions, which it does not call)
#   frame      corner_gains_evaluate's own frame (-fstack-usage)
#   stack      measured high-water mark of one evaluation, callees included (bench.c
#              paints the stack), the worst over the 144 points of a 12 x 12 grid
#   insns      instructions per evaluation counted by qemu, mean over the same grid:
#              qemu runs with one instruction per translation block (-singlestep) and
#              logs every executed block (-d nochain,exec); the count of a run with one
#              extra pass over the grid minus that of a run without it, less the same
#              difference for an empty evaluation (the loop's own instructions), divided
#              by 144.
#
#   figures.sh [--grid N]      (the table strategy's grid; default 33, fcl's default)
#   figures.sh --cog-exact     (only the exact strategy of models/paper-fuzzy-pid-exact.fcl,
#                               the analytic centroid, in f32, q15 and q16.16)
#   figures.sh --forms         (only the exact strategy in f32, both models, in each code
#                               form: plain, --cell-plan and --unroll)
#
# fcl as in build.sh ($FCL, or the release binary). Takes a few minutes (the logged runs).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
grid=33 floats="f32 q15 q16.16 f64" strategies="exact table" label_exact=exact
models=default forms=plain
case "${1:-}" in
    --grid) grid=${2:?--grid needs a value} ;;
    --cog-exact)
        export MODEL="$root/models/paper-fuzzy-pid-exact.fcl"
        floats="f32 q15 q16.16" strategies=exact label_exact="exact, COG_EXACT" ;;
    --forms) floats=f32 strategies=exact models="default cog-exact" forms="plain cell-plan unroll" ;;
    "") ;;
    *) echo "figures.sh: unknown option $1" >&2; exit 2 ;;
esac
points=144
cpu=(-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Instructions executed by an image, one logged translation block per instruction.
count() {
    qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -singlestep -d nochain,exec \
        -kernel "$1" 2>&1 >/dev/null | grep -c '^Trace'
}

echo "| \`--float\` | strategy | opt | flash (bytes) | RAM (bytes) | linked evaluate (bytes) | frame (bytes) | stack (bytes) | instructions / evaluation |"
echo "|---|---|---|---|---|---|---|---|---|"
for model in $models; do
    for form in $forms; do
        if [ "$model" = cog-exact ]; then
            export MODEL="$root/models/paper-fuzzy-pid-exact.fcl" label_exact="exact, COG_EXACT"
        fi
        for float in $floats; do
            for strategy in $strategies; do
                for opt in -O2 -Os; do
                    dir="$work/$model-$form-$float-$strategy$opt"
                    extra=()
                    [ "$strategy" = exact ] || extra=(--grid "$grid")
                    "$here/build.sh" --bench --float "$float" --strategy "$strategy" "${extra[@]}" \
                        --form "$form" --opt "$opt" "$dir"
                    read -r text data bss _ < <(arm-none-eabi-size "$dir/corner_gains.o" | tail -1)
                    arm-none-eabi-gcc "${cpu[@]}" -nostdlib -Wl,--gc-sections \
                        -Wl,-e,corner_gains_evaluate "$dir/corner_gains.o" -lc -lgcc -o "$dir/alone.elf"
                    read -r linked _ < <(arm-none-eabi-size "$dir/alone.elf" | tail -1)
                    frame=$(awk -F'\t' '$1 ~ /:corner_gains_evaluate$/ { print $2 }' "$dir/corner_gains.su")
                    stack=$(cd "$dir" && qemu-system-arm -M mps2-an386 -nographic -monitor none \
                        -serial none -semihosting-config enable=on,target=native \
                        -kernel bench-0.elf | awk '/^stack/ { print $2 }')
                    b0=$(count "$dir/bench-0.elf") b1=$(count "$dir/bench-1.elf")
                    n0=$(count "$dir/null-0.elf") n1=$(count "$dir/null-1.elf")
                    insns=$(awk -v a="$b0" -v b="$b1" -v c="$n0" -v d="$n1" -v p="$points" \
                        'BEGIN { printf "%.0f", ((b - a) - (d - c)) / p }')
                    label=$label_exact
                    [ "$strategy" = exact ] || label="table $grid×$grid"
                    [ "$form" = plain ] || label="$label, --$form"
                    echo "| $float | $label | $opt | $text | $((data + bss)) | $linked | $frame | $stack | $insns |"
                done
            done
        done
    done
done
