/*
 * fuzz_common.c - the checks, the work budget and the set-up the harnesses
 * share (fuzz.h).
 */
#include "fuzz.h"

#include <gsl/gsl_errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* One input at a time per process: one budget, one watchdog. */
static hd_budget fz_budget;
static atomic_int fz_active;     /* 1 while a handler call runs under it */
static atomic_llong fz_start_us; /* its start (the watchdog's copy) */

static long long now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long long)ts.tv_sec * 1000000LL + ts.tv_nsec / 1000;
}

/* Every 5 ms: a call past its deadline, stretched FUZZ_SLOWDOWN times,
   gets its cancel flag (the server's watchdog, http.c, does the same
   unstretched). */
static void *fz_watchdog(void *arg)
{
    (void)arg;
    for (;;) {
        if (atomic_load(&fz_active)) {
            long long d = atomic_load(&fz_budget.deadline_us), t0 = atomic_load(&fz_start_us);
            if (d > 0 && now_us() > t0 + (long long)(FUZZ_SLOWDOWN * (double)(d - t0)))
                atomic_store(&fz_budget.cancel, 1);
        }
        struct timespec w = {0, 5000000};
        nanosleep(&w, NULL);
    }
    return NULL;
}

void fuzz_budget_begin(double max_seconds)
{
    atomic_store(&fz_active, 0);
    fz_budget.max_seconds = max_seconds;
    fz_budget.limit_s = 0.0;
    fz_budget.estimated = 0.0;
    atomic_store(&fz_budget.cancel, 0);
    atomic_store(&fz_budget.deadline_us, 0);
    fz_budget.start_us = now_us();
    atomic_store(&fz_start_us, fz_budget.start_us);
    hd_budget_bind(&fz_budget);
    atomic_store(&fz_active, 1);
}

void fuzz_budget_end(void)
{
    atomic_store(&fz_active, 0);
    hd_budget_bind(NULL);
}

void fuzz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("fuzz check failed: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    abort();
}

void fuzz_check_reply(const char *what, const hd_reply *r)
{
    int s = r->http_status;
    if (s != 200 && s != 400 && s != 413 && s != 422 && s != 500 && s != 503)
        fuzz_fail("%s: HTTP status %d", what, s);
    if (!r->body)
        fuzz_fail("%s: no body (status %d)", what, s);
    if (s != 200 && (r->body[0] != '{' || !strstr(r->body, "\"error\"")))
        fuzz_fail("%s: status %d without an error object: %.200s", what, s, r->body);
}

void fuzz_init_once(void)
{
    static int done;
    if (!done) {
        gsl_set_error_handler_off();
        atomic_init(&fz_budget.cancel, 0);
        atomic_init(&fz_budget.deadline_us, 0);
        pthread_t t;
        if (pthread_create(&t, NULL, fz_watchdog, NULL) != 0)
            fuzz_fail("cannot start the budget's watchdog");
        pthread_detach(t);
        done = 1;
    }
}
