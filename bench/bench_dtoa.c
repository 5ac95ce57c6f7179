/* bench_dtoa.c - the cost of writing one number: snprintf("%.17g"), the
 * former ju_format_number (the shortest of %.15g/%.16g/%.17g that reads
 * back, copied here) and dtoa_shortest (server/dtoa.c, what the service
 * uses now), over the same values in the same run.  Three sets: the
 * numbers of real answers, every number the JSON answer of a first-order
 * solve prints (default options, history 400) on the 24 scenes of
 * bench_solve (e = 0.01, N = 1; m in {1, 4.5, 10, 30}, v in {0.3, 1, 3},
 * alpha in {0, 0.05}; a refused scene is skipped), computed here with the
 * core library: the six history series and the scalar results, mostly
 * 16-17 significant digits; and NV numbers each (fixed seed) of random
 * finite 64-bit patterns (every exponent alike) and of typical result
 * values: a third computed full-precision numbers between 1e-6 and 1e4
 * (like 0.0123456789...), a third short decimals (like 1.29 or -3.4e-5), a
 * third small integers.  Per method and set, ns per number (the best of
 * PASSES passes, block by block); the target line judges the ratio
 * snprintf(%.17g) / dtoa_shortest on the numbers of real answers.
 * `make bench`, or build/bench_dtoa alone. */
#include "colimpact/colimpact.h"
#include "dtoa.h"
#include "../tests/dtoa_oracle.h"

#include "bench_util.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NV     200000
#define NREAL  100000 /* room for the numbers of the 24 answers (about 57,000) */
#define PASSES 5
#define BLOCK  2000
#define TARGET 10.0 /* at least 10x faster than snprintf("%.17g") */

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

static void put(double *x, int *n, double v)
{
    if (*n < NREAL)
        x[(*n)++] = v;
}

static void put_energy(double *x, int *n, const ci_energy *e)
{
    const double v[] = {e->tau, e->T_m, e->T_f, e->T_c, e->U_f, e->U_a, e->H};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        put(x, n, v[i]);
}

/* The numbers server/response.c prints for the nondimensional answer of
   one solve with every field, in its order (the contact flags are no
   numbers; compute_ms, a clock reading, is left out). */
static void answer_numbers(const ci_params *p, const ci_result *r, double *x, int *n)
{
    if (r->error_estimate >= 0.0)
        put(x, n, r->error_estimate);
    put(x, n, p->m);
    put(x, n, p->v);
    put(x, n, p->e);
    put(x, n, p->alpha);
    const double a[] = {r->cr,
                        r->cr_raw,
                        r->tau_cr,
                        r->cr_liftoff,
                        r->tau_liftoff,
                        r->peak_load,
                        r->tau_peak,
                        r->peak_load_primary,
                        r->tau_peak_primary,
                        r->linear_peak_load};
    for (size_t i = 0; i < sizeof a / sizeof a[0]; i++)
        put(x, n, a[i]);
    if (r->deformation_found)
        put(x, n, r->tau_deformation);
    int nc = r->n_contacts < CI_MAX_CONTACTS ? r->n_contacts : CI_MAX_CONTACTS;
    for (int i = 0; i < nc; i++) {
        put(x, n, r->contacts[i].start);
        put(x, n, r->contacts[i].end);
        put(x, n, r->contacts[i].peak_load);
        put(x, n, r->contacts[i].tau_peak);
    }
    put(x, n, r->tau_separation);
    put(x, n, r->tau_proof);
    put(x, n, r->final_velocity);
    put(x, n, r->tau_end);
    put_energy(x, n, &r->energy_initial);
    put_energy(x, n, &r->energy_rebound);
    put_energy(x, n, &r->energy_final);
    put(x, n, r->energy_drift);
    put(x, n, r->damping_work);
    const double *h[] = {r->h_tau, r->h_u0, r->h_du0, r->h_f, r->h_P, r->h_P1};
    for (size_t s = 0; s < sizeof h / sizeof h[0]; s++)
        for (int i = 0; i < r->n_hist; i++)
            put(x, n, h[s][i]);
    put(x, n, r->step_used);
    put(x, n, r->step_limit);
}

/* The numbers of the answers to the 24 scenes into x; returns how many
   (answers in *answers). */
static int real_answers(double *x, int *answers)
{
    const double ms[] = {1, 4.5, 10, 30}, vs[] = {0.3, 1, 3}, as[] = {0, 0.05};
    int n = 0;
    *answers = 0;
    for (int ia = 0; ia < 2; ia++)
        for (int iv = 0; iv < 3; iv++)
            for (int im = 0; im < 4; im++) {
                ci_params p = {ms[im], vs[iv], 0.01, as[ia], 1, 0.0};
                ci_options o;
                ci_options_default(&o);
                o.history = 400;
                ci_result r;
                ci_error e;
                if (ci_solve(CI_MODEL_FIRST_ORDER, &p, &o, &r, &e) != CI_OK)
                    continue; /* refused (m=30 v=3 alpha=0.05): no answer */
                answer_numbers(&p, &r, x, &n);
                ci_result_free(&r);
                (*answers)++;
            }
    return n;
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
    static double real[NREAL], sets[2][NV];
    static const char *names[3] = {"numbers of real answers", "random 64-bit patterns",
                                   "typical result values"};
    static int (*const fns[3])(double, char *) = {with_snprintf, old_format, dtoa_shortest};
    double ns[3][3];
    long sink = 0;
    int answers;

    gsl_set_error_handler_off();
    const int nreal = real_answers(real, &answers);
    if (nreal == 0 || nreal >= NREAL) {
        fprintf(stderr, "bench_dtoa: %d numbers of real answers (want 1 .. %d)\n", nreal,
                NREAL - 1);
        return 1;
    }
    random_patterns(sets[0], NV, 1);
    typical_values(sets[1], NV, 2);
    printf("bench_dtoa: ns per number, blocks of %d: the best of %d passes each; real answers: "
           "%d numbers of %d answers (history 400)\n",
           BLOCK, PASSES, nreal, answers);
    printf("%-24s %8s %16s %22s %15s %9s\n", "set", "numbers", "snprintf %.17g",
           "old ju_format_number", "dtoa_shortest", "ratio");
    for (int s = 0; s < 3; s++) {
        const double *x = s == 0 ? real : sets[s - 1];
        const int n = s == 0 ? nreal : NV;
        time_methods(fns, 3, x, n, ns[s], &sink);
        printf("%-24s %8d %16.1f %22.1f %15.1f %8.1fx\n", names[s], n, ns[s][0], ns[s][1], ns[s][2],
               ns[s][0] / ns[s][2]);
    }
    double ratio = ns[0][0] / ns[0][2];
    printf("ratio snprintf(%%.17g) / dtoa_shortest on the numbers of real answers: %.1fx (old "
           "ju_format_number / dtoa_shortest: %.1fx)\n",
           ratio, ns[0][1] / ns[0][2]);
    printf("target >= %.0fx snprintf(%%.17g) on the numbers of real answers: %s\n", TARGET,
           ratio >= TARGET ? "met" : "MISSED");
    return sink > 0 ? 0 : 1; /* uses the texts' lengths: the work cannot be dropped */
}
