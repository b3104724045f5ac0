/* The measuring firmware behind figures.sh: evaluates the generated controller on a
 * GRID x GRID grid over its input box once (measuring the stack), then BENCH_REPS more
 * times, and prints the stack high-water
 * mark of one evaluation. The evaluation is called through a volatile function pointer
 * and its first output stored to a volatile, so nothing is optimised away; nothing
 * printed depends on the number of passes.
 *
 * Instructions per evaluation are counted outside: figures.sh runs this image in qemu
 * with one instruction per translation block and logs every executed block, for
 * BENCH_REPS = 0 and 1; the difference, divided by the GRID * GRID evaluations, is the
 * mean number of instructions of one pass over the grid's points (setup, painting and
 * printing cancel). Built with BENCH_NULL, the evaluation is an empty function of the
 * same signature, which measures the loop's own instructions, subtracted by figures.sh.
 *
 * Stack: before the first pass the free stack below the current frame is painted with a
 * pattern; after one evaluation of every point, the lowest overwritten word gives the
 * deepest stack use of the evaluate call tree (measured from the stack pointer at the
 * call). */
#include <stdint.h>
#include <stdio.h>

#include "corner_gains.h"

#ifndef BENCH_REPS
#define BENCH_REPS 1
#endif
#define GRID 12

#if defined(FCL_F64)
typedef double num;
#elif defined(FCL_F32)
typedef float num;
#elif defined(FCL_Q16_16)
typedef int32_t num;
#elif defined(FCL_Q15)
typedef int16_t num;
#else
#error "define one of FCL_F64, FCL_F32, FCL_Q16_16, FCL_Q15"
#endif

#define PATTERN 0xC5A5C5A5u

extern uint32_t __stack_limit[];

typedef void (*evaluate_fn)(const num *, num *);

#ifdef BENCH_NULL
__attribute__((noinline)) static void null_evaluate(const num *in, num *out)
{
    __asm volatile("" : : "r"(in), "r"(out) : "memory");
}
static volatile evaluate_fn evaluate = null_evaluate;
#else
static volatile evaluate_fn evaluate = corner_gains_evaluate;
#endif

static num points[GRID * GRID][CORNER_GAINS_N_INPUTS];
static uint32_t sp_at_call;
static volatile num sink;

static uint32_t stack_pointer(void)
{
    uint32_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

/* Paints the stack from its limit up to just below this frame (its stack pointer). */
__attribute__((noinline)) static void paint(void)
{
    volatile uint32_t *w = __stack_limit;
    uint32_t top = stack_pointer() - 8u;
    while ((uint32_t)(uintptr_t)w < top) {
        *w++ = PATTERN;
    }
}

/* One evaluation, recording the stack pointer at the call. */
__attribute__((noinline)) static void measured(const num *in, num *out)
{
    sp_at_call = stack_pointer();
    evaluate(in, out);
}

static uint32_t high_water(void)
{
    const uint32_t *w = __stack_limit;
    while (*w == PATTERN) {
        ++w;
    }
    return sp_at_call - (uint32_t)(uintptr_t)w;
}

int main(void)
{
    num out[CORNER_GAINS_N_OUTPUTS] = {0};
    int i, j, k, r;
    for (i = 0; i < GRID; ++i) {
        for (j = 0; j < GRID; ++j) {
            for (k = 0; k < CORNER_GAINS_N_INPUTS; ++k) {
                double lo = (double)corner_gains_input_min[k];
                double hi = (double)corner_gains_input_max[k];
                double t = (double)(k == 0 ? i : j) / (GRID - 1);
                points[i * GRID + j][k] = (num)(lo + (hi - lo) * t);
            }
        }
    }
    paint();
    for (i = 0; i < GRID * GRID; ++i) {
        measured(points[i], out);
    }
    for (r = 0; r < BENCH_REPS; ++r) {
        for (i = 0; i < GRID * GRID; ++i) {
            evaluate(points[i], out);
            sink = out[0];
        }
    }
    printf("stack %lu\n", (unsigned long)high_water());
    return 0;
}
