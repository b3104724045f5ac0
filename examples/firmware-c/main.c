/* The firmware's main: reads points.csv from the host through semihosting (newlib's
 * librdimon turns fopen/fgets into SYS_OPEN/SYS_READ), evaluates the generated controller
 * (corner_gains.h, written by `fcl compile --target c` at build time) on each point, and
 * prints one CSV row per point on the host's stdout: the inputs as read, then the outputs
 * as real numbers.
 *
 * The number type is chosen at build time by FCL_F32, FCL_F64, FCL_Q15 or FCL_Q16_16.
 * Fixed-point inputs are converted from the parsed double the way the compiler's bound
 * measurement converts them (rounded to nearest, ties away from zero, then saturated),
 * so the board sees exactly the interface values the stated bound was measured on. Real
 * outputs are printed with enough digits to round-trip the interface value (every q15
 * and Q16.16 value of the outputs' range is exact in float). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "corner_gains.h"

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

/* A real input as the interface value of input i. */
static num to_interface(int i, double x)
{
#if defined(FCL_F64) || defined(FCL_F32)
    (void)i;
    return (num)x;
#else
#if defined(FCL_Q16_16)
    const double scale = 65536.0, lo = -2147483648.0, hi = 2147483647.0;
    (void)i;
#else
    const double scale = ldexp(1.0, 15 - corner_gains_input_exponent[i]);
    const double lo = -32768.0, hi = 32767.0;
#endif
    double q;
    if (x != x) {
        return 0;
    }
    q = round(x * scale);
    if (q < lo) {
        q = lo;
    }
    if (q > hi) {
        q = hi;
    }
    return (num)q;
#endif
}

/* An output's interface value as a real number. */
static double to_real(int o, num y)
{
#if defined(FCL_F64) || defined(FCL_F32)
    (void)o;
    return (double)y;
#elif defined(FCL_Q16_16)
    (void)o;
    return (double)y / 65536.0;
#else
    return ldexp((double)y, corner_gains_output_exponent[o] - 15);
#endif
}

/* Parses CORNER_GAINS_N_INPUTS comma-separated numbers; 0 when the line is not one. */
static int parse(const char *line, double x[CORNER_GAINS_N_INPUTS])
{
    char *end;
    int i;
    for (i = 0; i < CORNER_GAINS_N_INPUTS; ++i) {
        x[i] = strtod(line, &end);
        if (end == line) {
            return 0;
        }
        line = end;
        while (*line == ' ' || *line == '\t') {
            ++line;
        }
        if (i + 1 < CORNER_GAINS_N_INPUTS) {
            if (*line != ',') {
                return 0;
            }
            ++line;
        }
    }
    return *line == '\0' || *line == '\n' || *line == '\r';
}

int main(void)
{
    char line[256];
    unsigned long number = 0;
    int i;
    FILE *in = fopen("points.csv", "r");
    if (in == NULL) {
        fprintf(stderr, "firmware: cannot open points.csv through semihosting\n");
        return 1;
    }
    for (i = 0; i < CORNER_GAINS_N_INPUTS; ++i) {
        printf("%s,", corner_gains_input_names[i]);
    }
    for (i = 0; i < CORNER_GAINS_N_OUTPUTS; ++i) {
        printf(i + 1 < CORNER_GAINS_N_OUTPUTS ? "%s," : "%s\n", corner_gains_output_names[i]);
    }
    while (fgets(line, sizeof line, in) != NULL) {
        double x[CORNER_GAINS_N_INPUTS];
        num in_q[CORNER_GAINS_N_INPUTS], out_q[CORNER_GAINS_N_OUTPUTS];
        ++number;
        if (!parse(line, x)) {
            /* A header line is allowed first; anything else is an error. */
            if (number == 1) {
                continue;
            }
            line[strcspn(line, "\r\n")] = '\0';
            fprintf(stderr, "points.csv:%lu: expected %d comma-separated numbers, got `%s`\n",
                    number, CORNER_GAINS_N_INPUTS, line);
            fclose(in);
            return 1;
        }
        for (i = 0; i < CORNER_GAINS_N_INPUTS; ++i) {
            in_q[i] = to_interface(i, x[i]);
            printf("%.17g,", x[i]);
        }
        corner_gains_evaluate(in_q, out_q);
        for (i = 0; i < CORNER_GAINS_N_OUTPUTS; ++i) {
            printf(i + 1 < CORNER_GAINS_N_OUTPUTS ? "%.17g," : "%.17g\n", to_real(i, out_q[i]));
        }
    }
    fclose(in);
    return 0;
}
