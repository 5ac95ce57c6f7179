/*
 * http.h - the HTTP transport (libmicrohttpd): routes, limits, the result
 * cache per worker thread, the request log.  The answers come from the same
 * request handler as the command line (handler.h).
 */
#ifndef COLIMPACT_HTTP_H
#define COLIMPACT_HTTP_H

#define HTTP_MAX_REQUEST_S_DEFAULT   30
#define HTTP_LONG_QUEUE_DEFAULT      16   /* long requests waiting before 503 */
#define HTTP_SHORT_LANE_MS_DEFAULT   20.0 /* estimated ms above which work is long */
#define HTTP_MAX_CONNECTIONS_DEFAULT 8192 /* open at once, if the fd limit allows */
#define HTTP_PER_IP_DEFAULT          128  /* open at once from one address */
#define HTTP_READ_S_DEFAULT          10   /* for a request's headers and body to arrive */
#define HTTP_FD_RESERVE              128  /* descriptors kept for all but connections */
#define HTTP_CORS_MAX                16   /* --cors-origin given at most this often */

typedef struct {
    const char *bind;           /* listen address, IPv4 or IPv6 literal; default 127.0.0.1 */
    int port;                   /* 0: any free port (the "listening on" line says which) */
    const char *db;             /* SQLite cache file; default colimpact.db */
    int threads;                /* worker threads; default the number of cores */
    int max_inflight;           /* concurrent short-lane solves before 503; default = threads */
    int long_threads;           /* long-lane workers; default (0) = threads */
    int long_queue;             /* long requests waiting; over it 503 at once; default 16 */
    double short_lane_ms;       /* work estimated above it (ms) runs in the long lane; default 20 */
    long cache_rows;            /* rows kept in the cache before eviction */
    long long cache_bytes;      /* stored bytes (keys + compressed bodies) before eviction */
    int cache_queue;            /* answers waiting for the cache writer, at most (then dropped) */
    int conn_timeout_s;         /* an answer that makes no progress is dropped after it, seconds */
    int max_connections;        /* open connections at once; 0: 8192 or what the fd limit allows */
    int max_connections_per_ip; /* open connections from one address; default 128 */
    int request_read_s;         /* a request's headers and body must arrive within it, counted
                                   from the connection's start or the previous answer (so an
                                   idle keep-alive connection lasts it too); 0 = none; default 10 */
    int log_json;               /* the request log: 0 text lines, 1 JSON objects (reqlog.h) */
    int max_request_s;          /* work budget of a request, seconds (default 30; 0 = none): the
                                   estimate is refused above it, the computation cancelled at it */
    const char *cors_origin[HTTP_CORS_MAX]; /* comma-separated lists of the origins whose
                                               pages may call (http_nice.h; "*": any) */
    int n_cors_origin;                      /* 0: CORS off, no CORS header ever sent */
    const char *jobs_db; /* the job store (jobs.h); default: db with "-jobs" before its ".db" */
    int job_threads;     /* job workers; default 1 */
    int max_jobs;        /* jobs queued or running at once; default 64 */
    long jobs_keep;      /* finished jobs kept; default 1000 */
    int job_max_s;       /* a job's work budget, seconds (its estimate; 0 = none); default 3600 */
} http_config;

/* Defaults as documented (threads from the machine). */
void http_config_default(http_config *cfg);

/* Serve until SIGINT or SIGTERM; then finish in-flight requests, commit the
 * cache writer's queue, close the cache and return 0.  Returns 1 (with a
 * message on stderr) when the server cannot start (it cannot listen); an
 * unusable cache does not stop it: the cache is off, with a warning on stderr
 * and in /healthz, until the writer can turn it on (cache_writer.h).  Call from the main thread
 * before any other thread exists: it blocks the two signals for every thread it starts. */
int http_serve(const http_config *cfg);

#endif
