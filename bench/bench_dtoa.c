/* bench_dtoa.c - the cost of writing one number: snprintf("%.17g"), the
 * former ju_format_number (the shortest of %.15g/%.16g/%.17g that reads
 * back, copied here) and dtoa_shortest (server/dtoa.c, what the service
 * uses now), over the same values in the same run.  Two sets of NV numbers
 * each (fixed seed): random finite 64-bit patterns (every exponent alike),
 * and typical result values: a third computed full-precision numbers
 * between 1e-6 and 1e4 (like 0.0123456789...), a third short decimals
 * (like 1.29 or -3.4e-5), a third small integers.  Per method and set, ns
 * per number (the best of PASSES passes, block by block); then the ratio
 * snprintf(%.17g) / dtoa_shortest over both sets and the target line.
 * `make bench`, or build/bench_dtoa alone. */
#include "dtoa.h"

#include "bench_util.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NV     200000
#define PASSES 5
#define BLOCK  2000
#define TARGET 10.0 /* issue 10: at least 10x faster than snprintf("%.17g") */

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static double uniform(uint64_t *s)
{
    return (double)(splitmix(s) >> 11) * 0x1p-53;
}

static int with_snprintf(double x, char *buf)
{
    return snprintf(buf, DTOA_BUF, "%.17g", x);
}

/* ju_format_number before server/dtoa.c. */
static int old_format(double x, char *buf)
{
    int len = 0;
    if (!isfinite(x)) {
        memcpy(buf, "null", 5);
        return 4;
    }
    if (x == 0) {
        memcpy(buf, "0", 2);
        return 1;
    }
    for (int prec = 15; prec <= 17; prec++) {
        len = snprintf(buf, DTOA_BUF, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return len;
}

static void random_patterns(double *x, int n, uint64_t seed)
{
    for (int i = 0; i < n;) {
        uint64_t u = splitmix(&seed);
        double d;
        memcpy(&d, &u, sizeof d);
        if (isfinite(d))
            x[i++] = d;
    }
}

static void typical_values(double *x, int n, uint64_t seed)
{
    for (int i = 0; i < n; i++) {
        double sign = splitmix(&seed) & 1 ? -1 : 1;
        int e = (int)(splitmix(&seed) % 11) - 6; /* 1e-6 .. 1e4 */
        if (i % 3 == 0) {
            x[i] = sign * uniform(&seed) * pow(10, e);
        } else if (i % 3 == 1) {
            char text[32];
            unsigned digits = 1 + (unsigned)(splitmix(&seed) % 6);
            unsigned mant = (unsigned)(splitmix(&seed) % 1000000u) % (unsigned)pow(10, digits);
            snprintf(text, sizeof text, "%ue%d", mant, e - (int)digits + 1);
            x[i] = sign * strtod(text, NULL);
        } else {
            x[i] = (double)(splitmix(&seed) % 1001);
        }
    }
}

/* ns per number of each method over x[0..n): the set is cut into blocks
   of BLOCK numbers, each block timed PASSES times for every method in turn
   and its minimum kept; the minima are summed.  Interleaved and blockwise,
   so that another process taking the core (this VM is shared) spoils a
   block of one pass, not a whole method.  *sink keeps the work observable. */
static void time_methods(int (*const *fns)(double, char *), int nf, const double *x, int n,
                         double *ns, long *sink)
{
    char buf[DTOA_BUF];
    for (int f = 0; f < nf; f++)
        ns[f] = 0;
    for (int b = 0; b < n; b += BLOCK) {
        int e = b + BLOCK < n ? b + BLOCK : n;
        double best[8] = {1e30, 1e30, 1e30, 1e30, 1e30, 1e30, 1e30, 1e30};
        for (int p = 0; p < PASSES; p++)
            for (int f = 0; f < nf; f++) {
                long len = 0;
                double t0 = now_s();
                for (int i = b; i < e; i++)
                    len += fns[f](x[i], buf) + buf[0];
                double t = now_s() - t0;
                if (t < best[f])
                    best[f] = t;
                *sink += len;
            }
        for (int f = 0; f < nf; f++)
            ns[f] += best[f];
    }
    for (int f = 0; f < nf; f++)
        ns[f] *= 1e9 / n;
}

int main(void)
{
    static double sets[2][NV];
    static const char *names[2] = {"random 64-bit patterns", "typical result values"};
    static int (*const fns[3])(double, char *) = {with_snprintf, old_format, dtoa_shortest};
    double ns[2][3];
    long sink = 0;

    random_patterns(sets[0], NV, 1);
    typical_values(sets[1], NV, 2);
    printf("bench_dtoa: ns per number, %d numbers per set, blocks of %d: the best of %d passes each\n",
           NV, BLOCK, PASSES);
    printf("%-24s %16s %22s %15s %9s\n", "set", "snprintf %.17g", "old ju_format_number",
           "dtoa_shortest", "ratio");
    for (int s = 0; s < 2; s++) {
        time_methods(fns, 3, sets[s], NV, ns[s], &sink);
        printf("%-24s %16.1f %22.1f %15.1f %8.1fx\n", names[s], ns[s][0], ns[s][1], ns[s][2],
               ns[s][0] / ns[s][2]);
    }
    double all[3];
    for (int f = 0; f < 3; f++)
        all[f] = 0.5 * (ns[0][f] + ns[1][f]);
    double ratio = all[0] / all[2];
    printf("%-24s %16.1f %22.1f %15.1f %8.1fx\n", "both sets", all[0], all[1], all[2], ratio);
    printf("ratio snprintf(%%.17g) / dtoa_shortest: %.1fx (old ju_format_number / dtoa_shortest: "
           "%.1fx)\n",
           ratio, all[1] / all[2]);
    printf("target >= %.0fx snprintf(%%.17g): %s\n", TARGET, ratio >= TARGET ? "met" : "MISSED");
    return sink > 0 ? 0 : 1; /* uses the texts' lengths: the work cannot be dropped */
}
