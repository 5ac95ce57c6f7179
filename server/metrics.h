/*
 * metrics.h - the HTTP server's counters and their Prometheus text
 * exposition (format version 0.0.4), for GET /metrics.
 *
 * Counters are C11 atomics added to with relaxed order on the request path
 * (no lock); a scrape reads each once.  The histogram keeps one counter
 * per bucket (not cumulative) and writes them added up, so that the
 * written buckets always rise to the +Inf bucket, which is the count.
 * What the server reads elsewhere at scrape time (lanes, cache) comes in
 * an mx_gauges.
 *
 * Thread-safe; no global state (the server owns its metrics).
 */
#ifndef COLIMPACT_METRICS_H
#define COLIMPACT_METRICS_H

#include "note.h"

/* The Content-Type of the exposition. */
#define MX_CONTENT_TYPE "text/plain; version=0.0.4; charset=utf-8"

/* Why a request was not answered 2xx: each such answer has one reason. */
typedef enum {
    MX_REFUSAL_BAD_REQUEST = 0, /* 400: the request's content (field named) */
    MX_REFUSAL_PROTOCOL,        /* 400, 501: framing, target or Host refused before routing */
    MX_REFUSAL_NOT_FOUND,       /* 404 */
    MX_REFUSAL_METHOD,          /* 405 */
    MX_REFUSAL_TOO_LARGE,       /* 413 */
    MX_REFUSAL_MEDIA_TYPE,      /* 415 */
    MX_REFUSAL_BUDGET,          /* 422 limit_exceeded: estimated over the work budget */
    MX_REFUSAL_UNANSWERABLE,    /* 422 other: the model cannot answer (unstable step, ...) */
    MX_REFUSAL_BUSY,            /* 503 overloaded: the short lane's in-flight cap */
    MX_REFUSAL_LONG_LANE_FULL,  /* 503 overloaded: the long lane's places are taken */
    MX_REFUSAL_DEADLINE,    /* 503 deadline_exceeded: stopped (or not started) at the deadline */
    MX_REFUSAL_CLIENT_GONE, /* 503 deadline_exceeded: the client left, the work was cancelled */
    MX_REFUSAL_INTERNAL,    /* 500 */
    MX_REFUSAL_OTHER,       /* any other status >= 400 */
    MX_REFUSALS
} mx_refusal;

/* The label value of a reason ("bad_request", ...). */
const char *mx_refusal_name(mx_refusal r);

/* The histogram's upper bounds, seconds: 0.0005 ... 30, then +Inf. */
enum { MX_BUCKETS = 16 };

typedef struct metrics metrics;

/* Counters for n endpoints named by the paths (the array is copied, the
   strings borrowed: they must outlive the metrics); a request to none of them counts as endpoint
   "other". start_s: the process start, seconds since the epoch.  NULL when out of memory. */
metrics *mx_new(const char *const *paths, int n, double start_s);
void mx_free(metrics *m);

/* One answer sent: endpoint index (< 0 or >= n: "other"), HTTP status,
   seconds from the request's arrival to its answer. */
void mx_request(metrics *m, int endpoint, int status, double seconds);

/* One refusal (a non-2xx answer) for reason r. */
void mx_refused(metrics *m, mx_refusal r);

/* What the request's handler noted: solves by model, cache hits, misses. */
void mx_noted(metrics *m, const hd_note *n);

/* Read at scrape time by the transport. */
typedef struct {
    int short_in_flight, short_limit; /* the short lane: computing now, at most */
    int long_running, long_threads;   /* the long lane: running now, workers */
    int long_waiting, long_queue;     /* waiting now, places */
    int requests_open;                /* requests from arrival to completion */
    int cache_on;                     /* 1: the cache is on */
    long long cache_rows;             /* rows and stored bytes (< 0: unknown) */
    long long cache_bytes;
    unsigned long long writes_committed, writes_dropped, writes_failed;
    long long writes_queued;
    int jobs_on;                   /* 1: the job store is open */
    int jobs_queued, jobs_running; /* long jobs ("async": true) now */
} mx_gauges;

/* The exposition text (malloc'd; free it), or NULL when out of memory. */
char *mx_render(metrics *m, const mx_gauges *g);

#endif
