/* parallel.c - the parallel-for of parallel.h: a small pool of POSIX
 * threads started per call, each taking the next index from an atomic
 * counter. */
#include "parallel.h"

#include "colimpact/sweep.h"

#include <pthread.h>
#include <stdatomic.h>

typedef struct {
    par_fn fn;
    void *ctx;
    int n;
    atomic_int next;
} par_loop;

static void *par_worker(void *arg)
{
    par_loop *lp = arg;
    for (;;) {
        int i = atomic_fetch_add(&lp->next, 1);
        if (i >= lp->n)
            return NULL;
        lp->fn(lp->ctx, i);
    }
}

void par_for(int n, int threads, par_fn fn, void *ctx)
{
    par_loop lp = {fn, ctx, n, 0};
    atomic_init(&lp.next, 0);
    if (threads < 1)
        threads = 1;
    if (threads > CI_THREADS_MAX)
        threads = CI_THREADS_MAX;
    if (threads > n)
        threads = n;
    pthread_t tid[CI_THREADS_MAX];
    int started = 0;
    for (int t = 1; t < threads; t++) {
        if (pthread_create(&tid[started], NULL, par_worker, &lp) != 0)
            break; /* fewer threads: the caller's still finishes the loop */
        started++;
    }
    par_worker(&lp);
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
}
