/* test_chart.c - the Pareto front selection of the speed-accuracy chart
 * (bench/pareto.c): a hand-made case, ties, failed settings, and a brute
 * force check of the definition on pseudo-random points. */
#include "../../bench/pareto.h"

#include <criterion/criterion.h>
#include <math.h>

TestSuite(chart);

Test(chart, hand_made_front)
{
    /* 2 (cost 3, err 7) is beaten by 1 (cost 2, err 5);
       3 (cost 4, err 1) loses to 4 (cost 4, err 0.5); 5 ties 4 on error at
       a higher cost; 6 failed. */
    const double cost[7] = {1, 2, 3, 4, 4, 5, NAN};
    const double err[7] = {10, 5, 7, 1, 0.5, 0.5, 1e-9};
    int idx[7];
    int n = pareto_front(cost, err, 7, idx);
    cr_assert_eq(n, 3);
    cr_expect_eq(idx[0], 0);
    cr_expect_eq(idx[1], 1);
    cr_expect_eq(idx[2], 4);
}

Test(chart, equal_points_keep_the_first)
{
    const double cost[3] = {2, 2, 1}, err[3] = {1, 1, 3};
    int idx[3];
    int n = pareto_front(cost, err, 3, idx);
    cr_assert_eq(n, 2);
    cr_expect_eq(idx[0], 2);
    cr_expect_eq(idx[1], 0);
}

Test(chart, nothing_finite_gives_an_empty_front)
{
    const double cost[2] = {NAN, 1}, err[2] = {1, INFINITY};
    int idx[2];
    cr_expect_eq(pareto_front(cost, err, 2, idx), 0);
    cr_expect_eq(pareto_front(cost, err, 0, idx), 0);
}

static int dominates(double c1, double e1, double c2, double e2)
{
    return c1 <= c2 && e1 <= e2 && (c1 < c2 || e1 < e2);
}

Test(chart, front_matches_the_definition)
{
    enum { N = 200 };
    double cost[N], err[N];
    unsigned long s = 12345;
    for (int i = 0; i < N; i++) { /* coarse values so that ties occur */
        s = s * 6364136223846793005UL + 1442695040888963407UL;
        cost[i] = (double)((s >> 33) % 50);
        s = s * 6364136223846793005UL + 1442695040888963407UL;
        err[i] = (double)((s >> 33) % 50);
    }
    int idx[N], on[N] = {0};
    int n = pareto_front(cost, err, N, idx);
    cr_assert_gt(n, 0);
    for (int k = 0; k < n; k++) {
        on[idx[k]] = 1;
        if (k > 0) {
            cr_expect_gt(cost[idx[k]], cost[idx[k - 1]]);
            cr_expect_lt(err[idx[k]], err[idx[k - 1]]);
        }
    }
    for (int i = 0; i < N; i++) {
        int dominated = 0, equal_earlier = 0;
        for (int j = 0; j < N; j++) {
            dominated |= dominates(cost[j], err[j], cost[i], err[i]);
            equal_earlier |= j < i && cost[j] == cost[i] && err[j] == err[i];
        }
        /* On the front exactly when nothing dominates it and no earlier
           point equals it. */
        cr_expect_eq(on[i], !dominated && !equal_earlier, "point %d (%g, %g)", i, cost[i], err[i]);
    }
}
