/* parallel.h - one parallel-for for the core: indices handed out one at a
 * time from a shared counter (the work items differ a lot in cost, so static
 * blocks would leave a core idle).  Internal. */
#ifndef CI_PARALLEL_H
#define CI_PARALLEL_H

/* The body of the loop: item i of ctx. */
typedef void (*par_fn)(void *ctx, int i);

/* fn(ctx, i) for every i in [0, n), on up to threads threads (clamped to
   [1, CI_THREADS_MAX] and to n), the caller's thread among them; returns
   when all are done.  If a thread cannot be started, fewer do the work.
   fn must be safe to run concurrently for different i. */
void par_for(int n, int threads, par_fn fn, void *ctx);

#endif
