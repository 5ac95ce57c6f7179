/* pareto.h - the Pareto front of (cost, error) points: the cheapest way to
 * reach each error level.  Pure logic, shared by the chart and its test. */
#ifndef PARETO_H
#define PARETO_H

/* Indices of the points on the front of (cost[i], err[i]), i < n, written to
 * idx (room for n) in increasing cost and strictly decreasing error.  A point
 * is on the front when no other point is at most as costly and at most as
 * wrong with one of the two strictly better; of equal points the first index
 * is kept.  Points with a non-finite cost or error (failed settings) are
 * skipped.  Returns the number written.  Units are the caller's. */
int pareto_front(const double *cost, const double *err, int n, int *idx);

#endif
