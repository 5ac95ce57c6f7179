/* bench_regions.c - the region map of the speed target (e = 0.01,
 * alpha = 0, m in [0.01, 1000], v in [0.03, 30], default grid and
 * tolerances): median of 5 runs on 1 and on 2 threads, the speed-up, and
 * the same for alpha = 0.05.  `make bench`. */
#include "colimpact/regions.h"

#include "bench_util.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double median_ms(double alpha, int threads, long *solves)
{
    double t[5];
    for (int k = 0; k < 5; k++) {
        ci_regions_req rq;
        ci_regions_req_default(&rq);
        rq.e = 0.01;
        rq.alpha = alpha;
        rq.threads = threads;
        ci_regions r;
        ci_error e;
        double t0 = (1e3 * now_s());
        if (ci_regions_compute(&rq, &r, &e) != CI_OK) {
            printf("failed: %s (%s)\n", e.message, e.field);
            exit(1);
        }
        t[k] = (1e3 * now_s()) - t0;
        *solves = r.solves;
        ci_regions_free(&r);
    }
    qsort(t, 5, sizeof t[0], cmp_d);
    return t[2];
}

int main(void)
{
    gsl_set_error_handler_off();
    printf("regions, m [0.01, 1000] x v [0.03, 30], e = 0.01, default grid (median of 5)\n");
    printf("%-8s %10s %10s %10s %8s\n", "alpha", "1 thr ms", "2 thr ms", "speed-up", "solves");
    const double alphas[] = {0.0, 0.05};
    for (int i = 0; i < 2; i++) {
        long s1 = 0, s2 = 0;
        double a = median_ms(alphas[i], 1, &s1), b = median_ms(alphas[i], 2, &s2);
        printf("%-8g %10.1f %10.1f %10.2f %8ld\n", alphas[i], a, b, a / b, s1);
    }
    printf("target: under 200 ms on one core for alpha = 0, and a speed-up from the "
           "second core\n");
    return 0;
}
