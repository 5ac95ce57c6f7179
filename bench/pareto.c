/* pareto.c - the Pareto front by a sort on cost and a sweep on error. */
#include "pareto.h"

#include <math.h>

int pareto_front(const double *cost, const double *err, int n, int *idx)
{
    int m = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(cost[i]) && isfinite(err[i]))
            idx[m++] = i;
    /* Insertion sort by (cost, err, index): n is a few dozen settings. */
    for (int i = 1; i < m; i++) {
        int k = idx[i], j = i - 1;
        while (j >= 0 &&
               (cost[idx[j]] > cost[k] || (cost[idx[j]] == cost[k] && err[idx[j]] > err[k]))) {
            idx[j + 1] = idx[j];
            j--;
        }
        idx[j + 1] = k;
    }
    /* Sweep: keep a point only if it beats every cheaper one on error. */
    int out = 0;
    for (int i = 0; i < m; i++)
        if (out == 0 || err[idx[i]] < err[idx[out - 1]])
            idx[out++] = idx[i];
    return out;
}
