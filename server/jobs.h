/*
 * jobs.h - long jobs: a map, sweep or batch submitted with "async": true
 * runs here, on its own workers, while the client polls GET /v1/jobs/ID.
 *
 * Every job is a row of the job store (job_store.h) from the moment it is
 * accepted; its answer is stored there when it ends.  A server that stops
 * (SIGTERM) puts its running jobs back in the queue; one that dies finds
 * them running at its next start and runs them again from the start (a
 * restart), failing a job interrupted more than JOBS_MAX_RESTARTS times.
 * Finished jobs are kept until deleted, the oldest removed past
 * jobs_config.keep.
 *
 * A running job reports its progress: the model runs done (ci_meter.runs)
 * against the solves its admitted work expects (ci_work.solves), the time
 * elapsed and, from the rate so far, the time remaining.
 *
 * Thread-safe.
 */
#ifndef COLIMPACT_JOBS_H
#define COLIMPACT_JOBS_H

#include <stddef.h>

#include "handler.h"
#include "job_store.h"

#define JOBS_MAX_RESTARTS        2     /* a job found interrupted more often fails */
#define JOBS_THREADS_DEFAULT     1     /* job workers */
#define JOBS_MAX_ACTIVE_DEFAULT  64    /* jobs queued or running at once */
#define JOBS_KEEP_DEFAULT        1000L /* finished jobs kept */
#define JOBS_MAX_SECONDS_DEFAULT 3600  /* a job's work budget (its estimate), seconds */

typedef struct {
    const char *db;     /* the job store file */
    int threads;        /* job workers, >= 1 */
    int max_active;     /* jobs queued or running at once; past it 503 */
    long keep;          /* finished jobs kept */
    double max_seconds; /* a job's estimated work at most (0 = none) */
} jobs_config;

/* What runs a job: the handler of path on body[0..len) for a transport
   that takes accept, in the calling thread (whose budget and progress the
   jobs code has bound), into *out (the caller frees out->body). */
typedef void (*jobs_run_fn)(void *ctx, const char *path, const char *body, size_t len, int accept,
                            hd_reply *out);

typedef struct jobs jobs;

/* Open the store, recover what a previous run left (job_store.h
   js_recover) and start the workers: NULL with why when the store cannot
   be opened.  ctx is passed to run; neither is owned. */
jobs *jobs_start(const jobs_config *cfg, jobs_run_fn run, void *ctx, char *why, size_t whylen);

/* Stop: running jobs are cancelled and queued again for the next start;
   the workers are joined and the store closed. */
void jobs_stop(jobs *j);

/* A request to keep as a job (not owned: copied into the store). */
typedef struct {
    const char *path; /* the endpoint ("/v1/regions") */
    const char *body; /* its body[0..len) */
    size_t len;
    int accept; /* the formats its transport takes (hd_accept) */
} jobs_request;

/* Accept rq as a job: queued, or done at once with *final (a cache hit
   found while the request was checked; NULL: none).  0 with *out the 202
   answer {"id", "state", "location"} and id filled; -1 with *out a 503
   (too many jobs) or a 500 (the store failed). */
int jobs_submit(jobs *j, const jobs_request *rq, const hd_reply *final, char id[JS_ID_LEN + 1],
                hd_reply *out);

/* GET /v1/jobs/ID: the job's state, progress and, when done, its JSON
   result (other formats: result_url, GET /v1/jobs/ID/result). */
void jobs_get(jobs *j, const char *id, hd_reply *out);

/* GET /v1/jobs/ID/result: the answer exactly as the synchronous request
   would have had it (its status, content type and body). */
void jobs_result(jobs *j, const char *id, hd_reply *out);

/* DELETE /v1/jobs/ID: a queued or running job is cancelled (200 with its
   state); a finished one is removed (204). */
void jobs_cancel(jobs *j, const char *id, hd_reply *out);

/* 1 when body is a JSON object whose "async" is true (the handler checks
   the rest, and refuses an async that is not true or false). */
int jobs_wanted(const char *body, size_t len);

/* Jobs queued and running now (for /metrics). */
void jobs_counts(jobs *j, int *queued, int *running);

#endif
