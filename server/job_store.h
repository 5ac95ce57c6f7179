/*
 * job_store.h - the long jobs of the HTTP service kept in SQLite, so that
 * a job and its result survive a restart of the server (jobs.h runs them).
 *
 * One database file of its own (not the result cache, which may be
 * thrown away: a job is a promise to a client), WAL mode,
 * synchronous=FULL: a job is accepted only once its row is on disk.  One
 * connection, used under the caller's lock (jobs.c holds one).
 *
 * Times are Unix seconds (CLOCK_REALTIME), 0 = not yet.  States are the
 * wire names: queued, running, done, failed, cancelled.
 */
#ifndef COLIMPACT_JOB_STORE_H
#define COLIMPACT_JOB_STORE_H

#include <stddef.h>

#define JS_ID_LEN    32 /* hex digits of a job id (128 random bits) */
#define JS_PATH_MAX  31 /* the endpoint's path ("/v1/regions") */
#define JS_STATE_MAX 15

typedef struct job_store job_store;

/* One job.  The strings it points at are owned by the row (js_row_free). */
typedef struct {
    char id[JS_ID_LEN + 1];
    char path[JS_PATH_MAX + 1];
    char state[JS_STATE_MAX + 1];
    int accept; /* the submitting request's hd_accept */
    double created, started, finished;
    int restarts; /* times the server died while it ran */
    long solves;  /* model runs it made (done), else 0 */
    char *body;   /* the request body (NUL-terminated), or NULL when not asked for */
    size_t body_len;
    int status;   /* the answer's HTTP status (done or failed), else 0 */
    char *ctype;  /* its Content-Type, or NULL for JSON */
    char *result; /* the answer's body (NUL-terminated), or NULL */
    size_t result_len;
} js_row;

/* Open (creating when missing) the store at path: NULL with why filled
   when it cannot be opened or is not a job store. */
job_store *js_open(const char *path, char *why, size_t whylen);
void js_close(job_store *s);

/* Insert a new job (its state, times, body, and result when it is done
   at once): 0, or -1. */
int js_insert(job_store *s, const js_row *r);

/* The job is running from t (its restarts as given): 0, or -1. */
int js_start(job_store *s, const char *id, double t);

/* The end of job r->id: r's state, answer (status, ctype, result),
   finished time and solves; only a queued or running job changes (a
   cancelled one stays cancelled): 1 changed, 0 not, -1 error. */
int js_finish(job_store *s, const js_row *r);

/* Back to queued (the server stops while it runs; it is resumed at the
   next start): 0, or -1. */
int js_requeue(job_store *s, const char *id);

/* Job id into *r (with its body and result when asked): 1 found, 0 not,
   -1 error. */
int js_get(job_store *s, const char *id, int with_body, int with_result, js_row *r);

/* Remove job id: 1 removed, 0 none, -1 error. */
int js_delete(job_store *s, const char *id);

/* After a start: a job found running was interrupted (the process died or
   was stopped): it gets another restart and is queued again, or, past
   max_restarts, fails with a 503 "interrupted" answer.  Then fn(ctx, id)
   for every queued job, oldest first.  Returns the jobs queued, or -1. */
int js_recover(job_store *s, int max_restarts, double now, void (*fn)(void *ctx, const char *id),
               void *ctx);

/* Finished jobs (done, failed, cancelled) beyond the newest keep are
   removed: the count removed, or -1. */
int js_trim(job_store *s, long keep);

/* Jobs in state (for /metrics): the count, or -1. */
long js_count(job_store *s, const char *state);

void js_row_free(js_row *r);

/* The last SQLite error of s, for logs. */
const char *js_error(job_store *s);

#endif
