/*
 * http.c - libmicrohttpd transport only: routing, body limits, the cap on
 * concurrent solves, one cache connection per worker thread, one log line
 * (reqlog.h) and the counters (metrics.h) per answer, clean shutdown.
 * Every answer is the handler's JSON.  What is refused before routing
 * (framing, request target, Host, media type) is decided by http_strict.h;
 * what an answer gains on its way out (gzip, ETag and 304, the opt-in CORS
 * headers and preflight) by http_nice.h.
 */
#include "http.h"

#include "analysis.h"
#include "batch.h"
#include "cache.h"
#include "cache_writer.h"
#include "clock.h"
#include "handler.h"
#include "http_nice.h"
#include "http_strict.h"
#include "jsonw.h"
#include "jobs.h"
#include "lane.h"
#include "metrics.h"
#include "note.h"
#include "reqlog.h"
#include "strbuf.h"
#include "watchdog.h"

#include <arpa/inet.h>
#include <errno.h>
#include <float.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define SHUTDOWN_WAIT_S 30
#define JOBS_PREFIX     "/v1/jobs/" /* longest wait for in-flight requests at shutdown */

typedef struct server server;
typedef struct request request;

/* One endpoint (the table `routes` below): its path, the methods it allows
   (the Allow value), whether it reads a request body, whether it computes
   (then it is budgeted and runs in a lane: start_compute), whether its 200
   carries the entity tag of its answer (the cached answers: ETag, and a
   304 for If-None-Match on GET and HEAD) and the function that answers it
   into rq->rep (and rq->cs, rq->svg).  A new endpoint is one line of the
   table and its run function. */
typedef struct {
    const char *path, *allow;
    int body, computes, tagged;
    void (*run)(server *sv, request *rq);
} route;

/* Per-server state shared by the worker threads (owned by http_serve). */
struct server {
    const http_config *cfg;
    pthread_key_t db_key; /* this thread's cache connection */
    cache_writer *writer; /* commits every thread's puts (cache_writer.h) */
    atomic_int inflight;  /* short-lane solves computing now (the 503 cap) */
    atomic_int active;    /* requests from first callback to completion */
    watchdog *wd;         /* deadlines of computations and of arriving requests */
    lane *long_lane;      /* long work, its connections suspended meanwhile */
    double short_s;       /* estimated seconds above which work goes to the long lane */
    metrics *mx;          /* the counters of GET /metrics */
    jobs *jobs;           /* long jobs ("async": true), or NULL when their store is off */
    rl_ids ids;           /* the request ids made here */
};

/* A response header beside Content-Type (name NULL: none). */
typedef struct {
    const char *name, *value;
} header;

/* Per-request state, from the first callback to the completion notice. */
struct request {
    const route *route; /* NULL: no such path */
    int started;        /* the first handler call (headers only) is done */
    int method_ok;
    int bad_media; /* a POST body not declared JSON: the 415 in media */
    int too_large;
    int preflight; /* a CORS preflight granted: the 204 */
    int answered;  /* a response is queued (413 on the headers) */
    strbuf body;   /* the request body as it arrives (at most HD_MAX_BODY) */
    double t0;
    uintptr_t target_end; /* where the raw target's string ends (on_uri) */
    hs_refusal early;     /* refused before routing, answered at once */
    hs_refusal media;
    /* What a computation needs, copied off the connection so that a
       long-lane worker can run it (compute()). */
    hd_accept accept;
    hd_query query; /* classify's query parameters, decoded, in order */
    hd_reply rep;
    hd_cache_state cs;
    int svg;
    wd_slot *slot;               /* the computation's budget */
    struct MHD_Connection *conn; /* for the long lane's resume */
    server *sv;
    int suspended;      /* waiting for the long lane */
    atomic_int replied; /* the long lane's answer is in rep */
    header extra;       /* a header the answer carries (Allow, Accept-Post, ...) */
    hd_note note;       /* what the handler did (solves, cache), for the log and metrics */
    int reason;         /* a refusal decided here: mx_refusal + 1; 0: from the answer */
    int cancel;         /* the budget's cancel flag when the answer went out */
    int del;            /* the method is DELETE (the jobs route) */
    char location[sizeof "/v1/jobs/" + JS_ID_LEN]; /* a new job's Location */
    char *target;           /* the raw request target, path and query (on_uri), or NULL */
    char addr[RL_ADDR_MAX]; /* the client's address */
    char id[RL_ID_MAX + 1]; /* the request id (X-Request-Id) */
};

void http_config_default(http_config *cfg)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    cfg->bind = "127.0.0.1";
    cfg->port = 8080;
    cfg->db = "colimpact.db";
    cfg->threads = n > 0 && n < 256 ? (int)n : 2;
    cfg->max_inflight = 0; /* = threads */
    cfg->cache_rows = 100000;
    cfg->cache_bytes = 512LL * 1024 * 1024;
    cfg->cache_queue = CW_QUEUE_ROWS;
    cfg->conn_timeout_s = 30;
    cfg->max_connections = 0;
    cfg->max_connections_per_ip = HTTP_PER_IP_DEFAULT;
    cfg->request_read_s = HTTP_READ_S_DEFAULT;
    cfg->long_threads = 0;
    cfg->long_queue = HTTP_LONG_QUEUE_DEFAULT;
    cfg->short_lane_ms = HTTP_SHORT_LANE_MS_DEFAULT;
    cfg->max_request_s = HTTP_MAX_REQUEST_S_DEFAULT;
    cfg->jobs_db = NULL;
    cfg->job_threads = JOBS_THREADS_DEFAULT;
    cfg->max_jobs = JOBS_MAX_ACTIVE_DEFAULT;
    cfg->jobs_keep = JOBS_KEEP_DEFAULT;
    cfg->job_max_s = JOBS_MAX_SECONDS_DEFAULT;
    cfg->n_cors_origin = 0;
}

/* Whether method is one of allow's ", "-separated methods (the Allow value). */
static int method_allowed(const char *allow, const char *method)
{
    size_t n = strlen(method);
    for (const char *p = allow; p && n > 0; p = strchr(p, ',')) {
        p += *p == ',' ? 2 : 0;
        if (strncmp(p, method, n) == 0 && (p[n] == ',' || p[n] == '\0'))
            return 1;
    }
    return 0;
}

/* Queue body (malloc'd, taken over) as the answer, with n headers.  The
   library sends no body on a HEAD or a 304, only its Content-Length (so a
   304 keeps the body the 200 would have sent: RFC 9110 8.6). */
static enum MHD_Result answer(struct MHD_Connection *conn, int status, char *body, size_t len,
                              const char *ctype, const header *h, int n)
{
    if (!body)
        return MHD_NO;
    struct MHD_Response *r = MHD_create_response_from_buffer_with_free_callback(len, body, free);
    if (!r) {
        free(body);
        return MHD_NO;
    }
    if (ctype) /* none on a 204 or 304: no body */
        MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, ctype);
    for (int i = 0; i < n; i++)
        if (h[i].name)
            MHD_add_response_header(r, h[i].name, h[i].value);
    enum MHD_Result ret = MHD_queue_response(conn, (unsigned)status, r);
    MHD_destroy_response(r);
    return ret;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* This thread's connection for the current cache file (cw_connection:
   reopened after the file was replaced), or NULL when the cache is off. */
static cache_db *thread_cache(server *sv)
{
    cache_db *db = pthread_getspecific(sv->db_key);
    cache_db *now = cw_connection(sv->writer, db);
    if (now != db)
        pthread_setspecific(sv->db_key, now);
    if (!now && cw_state(sv->writer, NULL, 0))
        fprintf(stderr,
                "warning: cache %s cannot be opened in this thread; answering "
                "without it\n",
                sv->cfg->db);
    return now;
}

/* GET /healthz: {"status":"ok"}, and while the cache is off (cache_writer.h)
   {"status":"ok","cache":"off","cache_reason":"..."}. */
static char *health_body(server *sv)
{
    char why[512];
    if (cw_state(sv->writer, why, sizeof why))
        return dup_str("{\"status\":\"ok\"}");
    strbuf b = STRBUF_INIT;
    jwriter jw;
    jw_init(&jw, &b);
    jw_obj(&jw, NULL);
    jw_str(&jw, "status", "ok", 2);
    jw_str(&jw, "cache", "off", 3);
    jw_str(&jw, "cache_reason", why, sizeof why);
    jw_end_obj(&jw);
    return sb_finish(&b);
}

/* What the client's Accept header lets the answer be. */
static hd_accept accept_of(struct MHD_Connection *conn)
{
    const char *a = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_ACCEPT);
    hd_format f = hd_format_from_accept(a);
    return f == HD_FORMAT_CSV ? HD_ACCEPT_CSV : f == HD_FORMAT_SVG ? HD_ACCEPT_SVG : HD_ACCEPT_JSON;
}

/* The client's address as text into addr ("" when unknown). */
static void client_addr(struct MHD_Connection *conn, char *addr, size_t n)
{
    const union MHD_ConnectionInfo *ad =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
    const struct sockaddr *sa = ad ? ad->client_addr : NULL;
    addr[0] = '\0';
    if (sa && sa->sa_family == AF_INET)
        inet_ntop(AF_INET, &((const struct sockaddr_in *)(const void *)sa)->sin_addr, addr,
                  (socklen_t)n);
    else if (sa && sa->sa_family == AF_INET6)
        inet_ntop(AF_INET6, &((const struct sockaddr_in6 *)(const void *)sa)->sin6_addr, addr,
                  (socklen_t)n);
}

/* The connection's read-deadline record (on_connection), or NULL. */
static wd_conn *conn_watch(struct MHD_Connection *conn)
{
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    return ci ? ci->socket_context : NULL;
}

static void run_health(server *sv, request *rq)
{
    rq->rep.http_status = 200;
    rq->rep.body = health_body(sv);
}

/* GET /metrics: the counters and what the lanes and the cache say now
   (never cached; answered in the thread that read it, whatever the long
   lane holds). */
static void run_metrics(server *sv, request *rq)
{
    mx_gauges g;
    memset(&g, 0, sizeof g);
    g.short_in_flight = atomic_load(&sv->inflight);
    g.short_limit = sv->cfg->max_inflight;
    g.long_threads = sv->cfg->long_threads;
    g.long_queue = sv->cfg->long_queue;
    if (sv->long_lane) {
        g.long_running = lane_running(sv->long_lane);
        g.long_waiting = lane_waiting(sv->long_lane);
    }
    g.requests_open = atomic_load(&sv->active);
    g.cache_on = cw_state(sv->writer, NULL, 0);
    cw_stats st;
    cw_get_stats(sv->writer, &st);
    g.cache_rows = st.rows;
    g.cache_bytes = st.bytes;
    g.writes_committed = st.committed;
    g.writes_dropped = st.dropped;
    g.writes_failed = st.failed;
    g.writes_queued = (long long)st.queued;
    if (sv->jobs) {
        g.jobs_on = 1;
        jobs_counts(sv->jobs, &g.jobs_queued, &g.jobs_running);
    }
    rq->rep.body = mx_render(sv->mx, &g);
    rq->rep.http_status = 200;
    rq->rep.content_type = MX_CONTENT_TYPE;
    if (!rq->rep.body)
        hd_reply_error(&rq->rep, 500, "out_of_memory", NULL, "the metrics could not be written");
}

static void run_version(server *sv, request *rq)
{
    (void)sv;
    rq->rep.http_status = 200;
    rq->rep.body = dup_str("{\"service\":\"" CI_VERSION
                           "\",\"api\":\"v1\",\"models\":{\"linear\":\"" CI_MODEL_VERSION_LINEAR
                           "\",\"first_order\":\"" CI_MODEL_VERSION_FO
                           "\",\"fe\":\"" CI_MODEL_VERSION_FE "\"}}");
}

static const char *body_of(const request *rq)
{
    return rq->body.s ? rq->body.s : "";
}

static void run_solve(server *sv, request *rq)
{
    hd_solve_as(body_of(rq), rq->body.len, thread_cache(sv), rq->accept, &rq->rep, &rq->cs);
}

/* One worker: the pool's other threads serve the rest. */
static void run_sweep(server *sv, request *rq)
{
    (void)sv;
    hd_sweep_as(body_of(rq), rq->body.len, 1, rq->accept, &rq->rep);
}

/* Every core: a map is costly once, then cached. */
static void run_regions(server *sv, request *rq)
{
    hd_regions(body_of(rq), rq->body.len, hd_threads(), thread_cache(sv), &rq->rep, &rq->cs,
               &rq->svg);
}

/* Every core for the scan; then cached. */
static void run_boundary(server *sv, request *rq)
{
    hd_boundary(body_of(rq), rq->body.len, hd_threads(), thread_cache(sv), &rq->rep, &rq->cs);
}

static void run_design(server *sv, request *rq)
{
    hd_design(body_of(rq), rq->body.len, hd_threads(), thread_cache(sv), &rq->rep, &rq->cs);
}

static void run_classify(server *sv, request *rq)
{
    hd_classify_query(&rq->query, hd_threads(), thread_cache(sv), &rq->rep, &rq->cs);
}

/* One worker, items in order, each through the cache. */
static void run_batch(server *sv, request *rq)
{
    hd_batch(body_of(rq), rq->body.len, thread_cache(sv), &rq->rep, NULL, NULL);
}

/* GET /v1/jobs/ID, GET /v1/jobs/ID/result, DELETE /v1/jobs/ID (jobs.h). */
static void run_jobs(server *sv, request *rq)
{
    char id[JS_ID_LEN + 8] = "";
    const char *t = rq->target ? rq->target + sizeof JOBS_PREFIX - 1 : "";
    size_t n = strcspn(t, "/?");
    int result = strncmp(t + n, "/result", 7) == 0 && (t[n + 7] == 0 || t[n + 7] == '?');
    snprintf(id, sizeof id, "%.*s", (int)(n < sizeof id ? n : sizeof id - 1), t);
    if (!sv->jobs)
        hd_reply_error(&rq->rep, 503, "jobs_off", NULL,
                       "this server keeps no jobs: its job store could not be opened (see its "
                       "log)");
    else if (t[n] && t[n] != '?' && !result)
        hd_reply_error(&rq->rep, 404, "not_found", "path",
                       "no such endpoint: /v1/jobs/ID or /v1/jobs/ID/result");
    else if (result && rq->del)
        hd_reply_error(&rq->rep, 405, "method_not_allowed", "method",
                       "a result is removed with its job: DELETE /v1/jobs/ID");
    else if (result)
        jobs_result(sv->jobs, id, &rq->rep);
    else if (rq->del)
        jobs_cancel(sv->jobs, id, &rq->rep);
    else
        jobs_get(sv->jobs, id, &rq->rep);
}

static const route routes[] = {
    {"/healthz", "GET, HEAD", 0, 0, 0, run_health},
    {"/v1/version", "GET, HEAD", 0, 0, 0, run_version},
    {"/v1/solve", "POST", 1, 1, 1, run_solve},
    {"/v1/sweep", "POST", 1, 1, 0, run_sweep},
    {"/v1/regions", "POST", 1, 1, 1, run_regions},
    {"/v1/classify", "GET, HEAD", 0, 1, 1, run_classify},
    {"/v1/batch", "POST", 1, 1, 0, run_batch},
    {"/v1/boundary", "POST", 1, 1, 1, run_boundary},
    {"/v1/design", "POST", 1, 1, 1, run_design},
    {"/metrics", "GET, HEAD", 0, 0, 0, run_metrics},
    {JOBS_PREFIX, "GET, HEAD, DELETE", 0, 0, 0, run_jobs}, /* and every path below it */
};

enum { N_ROUTES = sizeof routes / sizeof routes[0] };

static const route *route_of(const char *url)
{
    for (size_t i = 0; i < N_ROUTES; i++)
        if (strcmp(url, routes[i].path) == 0)
            return &routes[i];
    if (strncmp(url, JOBS_PREFIX, sizeof JOBS_PREFIX - 1) == 0 && url[sizeof JOBS_PREFIX - 1])
        return route_of(JOBS_PREFIX);
    return NULL;
}

static void compute(server *sv, request *rq);

/* The routes whose requests may be jobs ("async": true). */
static int takes_jobs(const route *r)
{
    return r->run == run_sweep || r->run == run_regions || r->run == run_batch;
}

/* A job's computation (jobs_run_fn), on a job worker. */
static void run_job(void *ctx, const char *path, const char *body, size_t len, int accept,
                    hd_reply *out)
{
    request rq;
    memset(&rq, 0, sizeof rq);
    rq.route = route_of(path);
    rq.body.s = (char *)body;
    rq.body.len = len;
    rq.accept = (hd_accept)accept;
    if (!rq.route || !takes_jobs(rq.route)) {
        hd_reply_error(out, 500, "internal", NULL, "a job of an unknown endpoint %s", path);
        return;
    }
    compute(ctx, &rq);
    *out = rq.rep;
    if (rq.svg && out->http_status == 200)
        out->content_type = HD_SVG_TYPE;
}

/* "async": true: the request checked here as a synchronous one would be
   (a bad one is answered at once), then kept as a job: 202 with its
   Location.  A request the cache answers is a job done at once. */
static void submit_job(server *sv, request *rq)
{
    hd_budget b;
    memset(&b, 0, sizeof b);
    b.max_seconds = sv->cfg->job_max_s;
    b.start_us = clock_us();
    b.defer_above_s = DBL_MIN; /* every piece of work: checked and estimated, not done */
    hd_budget_bind(&b);
    compute(sv, rq);
    hd_budget_bind(NULL);
    if (!b.deferred && rq->rep.http_status != 200)
        return;
    hd_reply now = rq->rep, out;
    if (rq->svg)
        now.content_type = HD_SVG_TYPE;
    char id[JS_ID_LEN + 1];
    jobs_request jr = {rq->route->path, body_of(rq), rq->body.len, rq->accept};
    int rc = jobs_submit(sv->jobs, &jr, b.deferred ? NULL : &now, id, &out);
    free(now.body);
    rq->rep = out;
    rq->cs = HD_CACHE_NONE;
    rq->svg = 0;
    if (rc == 0) {
        snprintf(rq->location, sizeof rq->location, JOBS_PREFIX "%s", id);
        rq->extra = (header){MHD_HTTP_HEADER_LOCATION, rq->location};
    } else if (out.http_status == 503) {
        rq->extra = (header){MHD_HTTP_HEADER_RETRY_AFTER, "5"};
    }
}

/* Run the request's handler in the calling thread, its budget bound by
   the caller: rq->rep, rq->cs and rq->svg are the answer.  Uses only what
   rq holds (no connection call): a long-lane worker runs it too. */
static void compute(server *sv, request *rq)
{
    rq->rep = (hd_reply){500, NULL, NULL};
    rq->cs = HD_CACHE_NONE;
    rq->svg = 0;
    hd_note_bind(&rq->note);
    rq->route->run(sv, rq);
    hd_note_bind(NULL);
}

/* A long-lane worker's job: the request's computation, then its connection
   resumed (on_request answers).  One that waited past its deadline, or
   whose client left, is not started. */
static void run_long(void *arg)
{
    request *rq = arg;
    hd_budget *b = wd_slot_budget(rq->slot);
    int why = b ? atomic_load(&b->cancel) : 0;
    if (why) {
        rq->cs = HD_CACHE_NONE;
        hd_reply_error(&rq->rep, 503, "deadline_exceeded", "options.max_seconds",
                       why == 2 ? "the client disconnected before the computation started"
                                : "the request waited in the long lane's queue past its "
                                  "deadline of %g s; retry later or ask for less work",
                       b->limit_s);
    } else {
        hd_budget_bind(b);
        compute(rq->sv, rq);
        hd_budget_bind(NULL);
    }
    lane_release(rq->sv->long_lane); /* before the client can send its next request */
    atomic_store(&rq->replied, 1);
    MHD_resume_connection(rq->conn);
}

/* One decoded query parameter, copied into the request's list. */
static enum MHD_Result on_query_arg(void *cls, enum MHD_ValueKind kind, const char *key,
                                    size_t key_size, const char *value, size_t value_size)
{
    (void)kind;
    hd_query_add(cls, key ? key : "", key ? key_size : 0, value, value_size);
    return MHD_YES;
}

/* The answer of a computing route, sent or (long work) handed to the long
   lane with the connection suspended: then 1 and nothing is queued yet. */
static int start_compute(server *sv, struct MHD_Connection *conn, request *rq)
{
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
    rq->accept = accept_of(conn);
    if (takes_jobs(rq->route) && jobs_wanted(rq->body.s, rq->body.len)) {
        if (sv->jobs)
            submit_job(sv, rq);
        else
            hd_reply_error(&rq->rep, 503, "jobs_off", NULL,
                           "this server keeps no jobs: its job store could not be opened (see "
                           "its log); ask without \"async\"");
        return 0;
    }
    if (rq->route->run == run_classify) /* every parameter, repeats too: the handler checks */
        MHD_get_connection_values_n(conn, MHD_GET_ARGUMENT_KIND, on_query_arg, &rq->query);
    rq->slot = wd_slot_begin(sv->wd, ci ? ci->connect_fd : -1, sv->cfg->max_request_s);
    hd_budget *b = wd_slot_budget(rq->slot);
    if (b)
        b->defer_above_s = sv->short_s;
    hd_budget_bind(b);
    compute(sv, rq);
    hd_budget_bind(NULL);
    if (!b || !b->deferred)
        return 0;
    /* Long work: again from the start in the long lane, the same deadline. */
    free(rq->rep.body);
    rq->rep.body = NULL;
    b->deferred = 0;
    b->defer_above_s = 0.0;
    b->estimated = 0.0;
    if (lane_reserve(sv->long_lane) != 0) {
        rq->cs = HD_CACHE_NONE;
        rq->reason = MX_REFUSAL_LONG_LANE_FULL + 1;
        rq->extra = (header){MHD_HTTP_HEADER_RETRY_AFTER, "1"};
        hd_reply_error(&rq->rep, 503, "overloaded", NULL,
                       "the long lane is full (%d running, %d waiting); retry shortly",
                       lane_running(sv->long_lane), lane_waiting(sv->long_lane));
        return 0;
    }
    rq->sv = sv;
    rq->conn = conn;
    rq->suspended = 1;
    MHD_suspend_connection(conn); /* before the worker can resume it */
    lane_submit(sv->long_lane, run_long, rq);
    return 1;
}

/* Whether an error answer's body says code ({"error":{"code":"...). */
static int error_code_is(const char *body, const char *code)
{
    static const char pre[] = "{\"error\":{\"code\":\"";
    size_t n = strlen(code);
    return strncmp(body, pre, sizeof pre - 1) == 0 &&
           strncmp(body + sizeof pre - 1, code, n) == 0 && body[sizeof pre - 1 + n] == '"';
}

/* Why an answer of status >= 300 refused: the transport's own reason, else
   the status and the body's error code. */
static mx_refusal reason_of(const request *rq, int status, const char *body)
{
    if (rq->reason > 0)
        return (mx_refusal)(rq->reason - 1);
    switch (status) {
    case 400:
        return MX_REFUSAL_BAD_REQUEST;
    case 404:
        return MX_REFUSAL_NOT_FOUND;
    case 405:
        return MX_REFUSAL_METHOD;
    case 413:
        return MX_REFUSAL_TOO_LARGE;
    case 415:
        return MX_REFUSAL_MEDIA_TYPE;
    case 422:
        return error_code_is(body, "limit_exceeded") ? MX_REFUSAL_BUDGET : MX_REFUSAL_UNANSWERABLE;
    case 500:
        return MX_REFUSAL_INTERNAL;
    case 503:
        if (error_code_is(body, "deadline_exceeded"))
            return rq->cancel == 2 ? MX_REFUSAL_CLIENT_GONE : MX_REFUSAL_DEADLINE;
        return error_code_is(body, "overloaded") ? MX_REFUSAL_BUSY : MX_REFUSAL_OTHER;
    default:
        return MX_REFUSAL_OTHER;
    }
}

static const char *cache_word(hd_cache_state cs)
{
    return cs == HD_CACHE_HIT            ? "hit"
           : cs == HD_CACHE_MISS         ? "miss"
           : cs == HD_CACHE_WRITE_FAILED ? "miss(write-failed)"
                                         : NULL;
}

/* The answer counted (metrics.h) and logged (reqlog.h): len bytes of body
   with status. */
static void account(server *sv, const request *rq, const char *url, const char *method, int status,
                    const char *body, size_t len)
{
    double ms = clock_ms() - rq->t0;
    const route *r = route_of(url);
    mx_request(sv->mx, r ? (int)(r - routes) : -1, status, ms / 1e3);
    if ((status < 200 || status > 299) && status != 304) /* a 304 is the answer, not a refusal */
        mx_refused(sv->mx, reason_of(rq, status, body));
    mx_noted(sv->mx, &rq->note);
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    rl_entry e = {(double)now.tv_sec + now.tv_nsec / 1e9,
                  rq->addr,
                  method,
                  rq->target ? rq->target : url,
                  status,
                  strcmp(method, "HEAD") == 0 || status == 304 ? 0 : (long long)len,
                  ms,
                  cache_word(rq->cs),
                  hd_note_model(&rq->note),
                  rq->id};
    rl_write(STDERR_FILENO, &e, sv->cfg->log_json ? RL_JSON : RL_TEXT);
}

/* The headers of an answer beside Content-Type. */
enum { MAX_HEADERS = 12 };
typedef struct {
    header h[MAX_HEADERS];
    int n;
    int vary_encoding;      /* a 200 large enough to be sent gzip-coded */
    char etag[HN_ETAG_MAX]; /* the ETag's value */
    char vary[32];          /* the Vary value */
} out_headers;

static void add_header(out_headers *o, const char *name, const char *value)
{
    if (name && o->n < MAX_HEADERS)
        o->h[o->n++] = (header){name, value};
}

/* An answer's status and body (malloc'd), len bytes. */
typedef struct {
    int status;
    char *body;
    size_t len;
} payload;

static const char *request_header(struct MHD_Connection *conn, const char *name)
{
    return MHD_lookup_connection_value(conn, MHD_HEADER_KIND, name);
}

/* What the client may read across origins (CORS), and send. */
#define CORS_EXPOSE        "X-Cache, X-Request-Id, Retry-After, ETag, Allow, Accept-Post"
#define CORS_ALLOW_HEADERS "Content-Type, Accept, X-Request-Id, If-None-Match, Accept-Encoding"
#define CORS_MAX_AGE       "600"

/* Whether the request's Origin is one of --cors-origin's: 0 no, 1 named, 2 by "*". */
static int cors_match(const server *sv, struct MHD_Connection *conn)
{
    const char *origin = request_header(conn, "Origin");
    int m = 0;
    for (int i = 0; i < sv->cfg->n_cors_origin && m != 1; i++) {
        int k = hn_origin_match(sv->cfg->cors_origin[i], origin);
        m = k > m || k == 1 ? k : m;
    }
    return m;
}

/* A CORS preflight the service grants: OPTIONS with Access-Control-Request-Method
   from an origin --cors-origin names. */
static int is_preflight(const server *sv, struct MHD_Connection *conn, const char *method)
{
    return sv->cfg->n_cors_origin > 0 && strcmp(method, "OPTIONS") == 0 &&
           request_header(conn, "Access-Control-Request-Method") && cors_match(sv, conn);
}

/* The CORS headers of an answer to a matching origin (none otherwise). */
static void cors_headers(const server *sv, struct MHD_Connection *conn, const request *rq,
                         out_headers *o)
{
    int m = sv->cfg->n_cors_origin > 0 ? cors_match(sv, conn) : 0;
    if (!m)
        return;
    add_header(o, "Access-Control-Allow-Origin", m == 2 ? "*" : request_header(conn, "Origin"));
    if (rq->preflight) {
        add_header(o, "Access-Control-Allow-Methods", rq->route->allow);
        add_header(o, "Access-Control-Allow-Headers", CORS_ALLOW_HEADERS);
        add_header(o, "Access-Control-Max-Age", CORS_MAX_AGE);
    } else {
        add_header(o, "Access-Control-Expose-Headers", CORS_EXPOSE);
    }
}

static int is_get_or_head(const char *method)
{
    return strcmp(method, "GET") == 0 || strcmp(method, "HEAD") == 0;
}

/* A 200's entity tag (the cached answers), If-None-Match (GET and HEAD:
   a 304 without a body; ignored on POST, README) and gzip (when accepted
   and at least HN_GZIP_MIN bytes; its own tag). */
static void nice_body(struct MHD_Connection *conn, const char *method, const request *rq,
                      out_headers *o, payload *p)
{
    int big = p->len >= HN_GZIP_MIN;
    int gz = big && hn_accepts_gzip(request_header(conn, MHD_HTTP_HEADER_ACCEPT_ENCODING));
    int tagged = rq->route && rq->route->tagged && rq->note.has_answer;
    o->vary_encoding = big;
    char *z = NULL;
    size_t zn = 0;
    if (gz && hn_gzip(p->body, p->len, &z, &zn) == 0) {
        free(p->body);
        p->body = z;
        p->len = zn;
    } else {
        gz = 0; /* out of memory: sent plain after all */
    }
    if (tagged) {
        hn_etag(rq->note.answer_hash, gz, o->etag);
        add_header(o, MHD_HTTP_HEADER_ETAG, o->etag);
    }
    if (tagged && is_get_or_head(method) &&
        hn_none_match(request_header(conn, MHD_HTTP_HEADER_IF_NONE_MATCH), o->etag))
        p->status = 304; /* the body stays for its length: answer() */
    else if (gz) {
        add_header(o, MHD_HTTP_HEADER_CONTENT_ENCODING, "gzip");
    }
}

/* Queue the answer in rq->rep (taken over), with rq->extra (Allow,
   Retry-After, ...), X-Request-Id, X-Cache when the cache was asked,
   ETag, gzip and CORS (nice_body, cors_headers); count and log it. */
static enum MHD_Result send_answer(server *sv, struct MHD_Connection *conn, const char *url,
                                   const char *method, request *rq)
{
    payload p = {rq->rep.http_status, rq->rep.body, 0};
    const char *ctype = rq->rep.content_type;
    out_headers o;
    memset(&o, 0, sizeof o);
    add_header(&o, rq->extra.name, rq->extra.value);
    add_header(&o, "X-Request-Id", rq->id);
    hd_budget *b = wd_slot_budget(rq->slot);
    rq->cancel = b ? atomic_load(&b->cancel) : 0;
    rq->rep.body = NULL;
    wd_slot_end(rq->slot, method, url, p.status);
    rq->slot = NULL;
    hd_cache_state cs = rq->cs;
    if (cs == HD_CACHE_HIT || cs == HD_CACHE_MISS || cs == HD_CACHE_WRITE_FAILED)
        add_header(&o, "X-Cache", cs == HD_CACHE_HIT ? "hit" : "miss");
    if (!p.body) { /* out of memory even for the error text */
        p.status = 500;
        p.body = dup_str("{\"error\":{\"code\":\"internal\",\"message\":\"out of memory\","
                         "\"field\":null}}");
        if (!p.body)
            return MHD_NO;
    }
    p.len = strlen(p.body);
    if (rq->svg && p.status == 200)
        ctype = "image/svg+xml";
    if (p.status == 200)
        nice_body(conn, method, rq, &o, &p);
    cors_headers(sv, conn, rq, &o);
    snprintf(o.vary, sizeof o.vary, "%s%s%s", sv->cfg->n_cors_origin ? "Origin" : "",
             sv->cfg->n_cors_origin && o.vary_encoding ? ", " : "",
             o.vary_encoding ? "Accept-Encoding" : "");
    if (o.vary[0])
        add_header(&o, MHD_HTTP_HEADER_VARY, o.vary);
    account(sv, rq, url, method, p.status, p.body, p.len);
    if (p.status == 204 || p.status == 304)
        ctype = NULL;
    else if (!ctype)
        ctype = "application/json";
    return answer(conn, p.status, p.body, p.len, ctype, o.h, o.n);
}

/* An error answer decided here, not by a handler. */
static void refuse(request *rq, int status, const char *code, const char *message,
                   const char *field)
{
    rq->rep = (hd_reply){status, hd_error_body(code, message, field), NULL};
    rq->cs = HD_CACHE_NONE;
}

static enum MHD_Result dispatch(server *sv, struct MHD_Connection *conn, const char *url,
                                const char *method, request *rq)
{
    const route *r = rq->route;
    wd_conn_reading(conn_watch(conn), 0); /* the request is in: computing and answering */
    if (rq->early.status) {               /* the framing or the target: nothing to route */
        refuse(rq, rq->early.status, rq->early.code, rq->early.message, rq->early.field);
        rq->reason = MX_REFUSAL_PROTOCOL + 1;
        rq->extra = (header){MHD_HTTP_HEADER_CONNECTION, "close"};
    } else if (!r) {
        refuse(rq, 404, "not_found", "no such endpoint", "path");
    } else if (!rq->method_ok && is_preflight(sv, conn, method)) {
        rq->rep = (hd_reply){204, dup_str(""), NULL}; /* its headers: cors_headers */
        rq->cs = HD_CACHE_NONE;
        rq->preflight = 1;
    } else if (!rq->method_ok) {
        refuse(rq, 405, "method_not_allowed", "method not allowed here (see Allow)", "method");
        rq->extra = (header){MHD_HTTP_HEADER_ALLOW, r->allow};
    } else if (rq->bad_media) { /* RFC 9110 15.5.16: say what would be accepted */
        refuse(rq, rq->media.status, rq->media.code, rq->media.message, rq->media.field);
        rq->extra = (header){"Accept-Post", "application/json, application/*+json"};
    } else if (rq->too_large) {
        refuse(rq, 413, "too_large", "the request body exceeds 1 MiB", "body");
    } else if (!r->computes) { /* answered at once, no budget */
        compute(sv, rq);
    } else if (atomic_fetch_add(&sv->inflight, 1) >= sv->cfg->max_inflight) {
        atomic_fetch_sub(&sv->inflight, 1);
        refuse(rq, 503, "overloaded", "too many solves in progress; retry shortly", NULL);
        rq->reason = MX_REFUSAL_BUSY + 1;
        rq->extra = (header){MHD_HTTP_HEADER_RETRY_AFTER, "1"};
    } else {
        int deferred = start_compute(sv, conn, rq);
        atomic_fetch_sub(&sv->inflight, 1);
        if (deferred)
            return MHD_YES;
    }
    return send_answer(sv, conn, url, method, rq);
}

/* A request's state, counted in sv->active until on_completed. */
static request *new_request(server *sv)
{
    request *rq = calloc(1, sizeof *rq);
    if (rq) {
        atomic_fetch_add(&sv->active, 1);
        rq->t0 = clock_ms();
    }
    return rq;
}

/* The request line is read, its headers not yet: the raw target (before
 * percent-decoding and before the query is split off) is checked here, the
 * one place libmicrohttpd shows it.  The request state starts here too and
 * becomes *con_cls; on_completed frees it, even when the library refuses
 * the headers itself. */
static void *on_uri(void *cls, const char *uri, struct MHD_Connection *conn)
{
    wd_conn_begun(conn_watch(conn));
    request *rq = new_request(cls);
    if (rq) {
        size_t n = strlen(uri);
        hs_check_target(uri, n, &rq->early);
        rq->target_end = (uintptr_t)uri + n;
        rq->target = dup_str(uri); /* for the log: the path with its query */
    }
    return rq;
}

/* MHD_get_connection_values callback: every header line, repeats included
 * (MHD_lookup_connection_value would see only the first). */
static enum MHD_Result count_header(void *cls, enum MHD_ValueKind kind, const char *key,
                                    const char *value)
{
    (void)kind;
    hs_headers_add(cls, key, value ? value : "");
    return MHD_YES;
}

/* Whether a raw NUL cut the target's string short.  libmicrohttpd 0.9.75
 * keeps the request line in place, the version right after the target and
 * its space, so a version that starts later than one byte past the
 * string's end means the target went on past a NUL.  Only addresses are
 * compared (nothing is read), within the line's buffer. */
static int target_cut(const request *rq, const char *version)
{
    uintptr_t v = (uintptr_t)version;
    return rq->target_end && version[0] && v > rq->target_end + 1 && v - rq->target_end < 65536;
}

/* The first handler call, headers only: what http_strict.h refuses, the
 * route and method, an oversized Content-Length.  Returns 1 when the answer
 * must go now (a refusal or 413), which makes the library close the
 * connection after it; every other error waits for the body, so keep-alive
 * survives it. */
static int intake(server *sv, struct MHD_Connection *conn, const char *url, const char *method,
                  const char *version, request *rq)
{
    rq->started = 1;
    rl_request_id(&sv->ids, MHD_lookup_connection_value(conn, MHD_HEADER_KIND, "X-Request-Id"),
                  rq->id);
    client_addr(conn, rq->addr, sizeof rq->addr);
    hs_headers h;
    memset(&h, 0, sizeof h);
    MHD_get_connection_values(conn, MHD_HEADER_KIND, count_header, &h);
    if (!rq->early.status && target_cut(rq, version))
        hs_refuse_nul_target(&rq->early);
    if (!rq->early.status)
        hs_check_headers(&h, strcmp(version, MHD_HTTP_VERSION_1_0) == 0, &rq->early);
    if (rq->early.status)
        return 1;
    rq->route = route_of(url);
    rq->method_ok = rq->route && method_allowed(rq->route->allow, method);
    rq->del = strcmp(method, "DELETE") == 0;
    if (rq->method_ok && rq->route->body)
        rq->bad_media = hs_check_media(&h, &rq->media);
    const char *cl =
        MHD_lookup_connection_value(conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
    if (cl && strtoull(cl, NULL, 10) > HD_MAX_BODY)
        rq->too_large = 1;
    return rq->too_large;
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *conn, const char *url,
                                  const char *method, const char *version, const char *upload,
                                  size_t *upload_size, void **con_cls)
{
    server *sv = cls;
    request *rq = *con_cls;
    if (!rq) /* on_uri could not allocate */
        rq = *con_cls = new_request(sv);
    if (!rq)
        return MHD_NO;
    if (!rq->started) {
        if (intake(sv, conn, url, method, version, rq)) {
            rq->answered = 1;
            return dispatch(sv, conn, url, method, rq);
        }
        return MHD_YES;
    }
    if (rq->suspended) { /* resumed by the long lane: its answer is ready */
        if (!atomic_load(&rq->replied))
            return MHD_YES;
        rq->suspended = 0;
        return send_answer(sv, conn, url, method, rq);
    }
    if (rq->answered) { /* discard what still arrives */
        *upload_size = 0;
        return MHD_YES;
    }
    if (*upload_size > 0) {
        if (!rq->too_large && rq->method_ok && !rq->bad_media && rq->route->body) {
            if (rq->body.len + *upload_size > HD_MAX_BODY) {
                rq->too_large = 1;
                sb_free(&rq->body);
            } else {
                sb_put(&rq->body, upload, *upload_size);
                if (rq->body.fail)
                    return MHD_NO;
            }
        }
        *upload_size = 0;
        return MHD_YES;
    }
    rq->answered = 1;
    return dispatch(sv, conn, url, method, rq);
}

static void on_completed(void *cls, struct MHD_Connection *conn, void **con_cls,
                         enum MHD_RequestTerminationCode toe)
{
    server *sv = cls;
    (void)toe;
    request *rq = *con_cls;
    wd_conn_reading(conn_watch(conn), 1); /* the next request's clock */
    if (rq) {
        /* no answer was sent */
        wd_slot_end(rq->slot, "(closed)", rq->route ? rq->route->path : "-", 0);
        hd_query_free(&rq->query);
        free(rq->target);
        free(rq->rep.body);
        sb_free(&rq->body);
        free(rq);
        *con_cls = NULL;
        atomic_fetch_sub(&sv->active, 1);
    }
}

/* Every connection is registered with the watchdog while it is open, for
   its read deadline; the closed notice comes before the library closes the
   socket (watchdog.h). */
static void on_connection(void *cls, struct MHD_Connection *conn, void **socket_context,
                          enum MHD_ConnectionNotificationCode toe)
{
    server *sv = cls;
    if (toe == MHD_CONNECTION_NOTIFY_STARTED) {
        const union MHD_ConnectionInfo *fd =
            MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
        char addr[INET6_ADDRSTRLEN];
        client_addr(conn, addr, sizeof addr);
        *socket_context = fd ? wd_conn_open(sv->wd, fd->connect_fd, addr) : NULL;
    } else {
        wd_conn_close(sv->wd, *socket_context);
        *socket_context = NULL;
    }
}

static void close_thread_cache(void *p)
{
    cache_close(p);
}

/* The cache at start: prepared and written by its writer, or, when there is
   no usable database at db, off with a warning (the writer tries again).
   NULL only when the writer itself cannot start. */
static cache_writer *start_cache(const char *db, const cw_config *wc)
{
    char warn[512] = "", why[256] = "";
    int rebuilt = 0;
    if (cache_prepare(db, &rebuilt, warn, sizeof warn) != 0) {
        fprintf(stderr, "warning: cache off (answering without it; retrying): %s\n", warn);
        return cw_start_off(db, wc, warn);
    }
    if (rebuilt)
        fprintf(stderr, "warning: %s\n", warn);
    cache_writer *w = cw_start(db, wc, why, sizeof why);
    if (w)
        return w;
    snprintf(warn, sizeof warn, "cache: %s: %s", db, why);
    fprintf(stderr, "warning: cache off (answering without it; retrying): %s\n", warn);
    return cw_start_off(db, wc, warn);
}

/* The open-file limit raised to its hard limit, and the connections it
   allows: what the caller asked for (0: HTTP_MAX_CONNECTIONS_DEFAULT), at
   most the descriptors left after HTTP_FD_RESERVE for the cache, logs and
   threads. */
static int connection_total(int asked)
{
    struct rlimit rl;
    long fds = 1024;
    if (getrlimit(RLIMIT_NOFILE, &rl) == 0) {
        if (rl.rlim_cur < rl.rlim_max) {
            rlim_t want = rl.rlim_max == RLIM_INFINITY ? 1048576 : rl.rlim_max;
            struct rlimit up = {want, rl.rlim_max};
            if (setrlimit(RLIMIT_NOFILE, &up) == 0)
                rl.rlim_cur = want;
        }
        fds = rl.rlim_cur == RLIM_INFINITY ? 1048576L : (long)rl.rlim_cur;
    }
    long room = fds - HTTP_FD_RESERVE;
    long want = asked > 0 ? asked : HTTP_MAX_CONNECTIONS_DEFAULT;
    if (room < 16)
        room = 16;
    if (want > room) {
        fprintf(stderr,
                "warning: %ld connections asked for, %ld file descriptors allow %ld; serving %ld\n",
                want, fds, room, room);
        want = room;
    }
    return (int)want;
}

/* Resume every connection still waiting for the long lane (shutdown past
   its wait): their computations are cancelled, the workers answer them. */
static void finish_long_lane(server *sv)
{
    wd_cancel_all(sv->wd);
    lane_stop(sv->long_lane); /* runs what waits (at once: cancelled) and joins */
    sv->long_lane = NULL;
}

/* An IPv4 or IPv6 listening address. */
typedef union {
    struct sockaddr sa;
    struct sockaddr_in in4;
    struct sockaddr_in6 in6;
} listen_addr;

/* The listening address of cfg->bind and cfg->port (IPv6 adds its flag to
 *flags); 0, or 1 with a message. */
static int parse_bind(const http_config *cfg, listen_addr *addr, unsigned *flags)
{
    memset(addr, 0, sizeof *addr);
    if (inet_pton(AF_INET, cfg->bind, &addr->in4.sin_addr) == 1) {
        addr->in4.sin_family = AF_INET;
        addr->in4.sin_port = htons((uint16_t)cfg->port);
    } else if (inet_pton(AF_INET6, cfg->bind, &addr->in6.sin6_addr) == 1) {
        addr->in6.sin6_family = AF_INET6;
        addr->in6.sin6_port = htons((uint16_t)cfg->port);
        *flags |= MHD_USE_IPv6;
    } else {
        fprintf(stderr, "colimpact: --bind %s is not an IPv4 or IPv6 address\n", cfg->bind);
        return 1;
    }
    return 0;
}

/* Stop accepting, let every request in progress be answered and sent
   (MHD_stop_daemon alone would drop queued answers), then stop the
   library, the watchdog and the cache writer, which commits what is
   queued. */
static void shut_down(server *sv, struct MHD_Daemon *d)
{
    MHD_socket lsock = MHD_quiesce_daemon(d);
    struct timespec tick = {0, 10 * 1000 * 1000};
    for (int i = 0; i < 100 * SHUTDOWN_WAIT_S && atomic_load(&sv->active) > 0; i++)
        nanosleep(&tick, NULL);
    if (atomic_load(&sv->active) > 0)
        fprintf(stderr, "colimpact: %d requests still open after %d s; closing them\n",
                atomic_load(&sv->active), SHUTDOWN_WAIT_S);
    /* No connection may stay suspended when the library stops. */
    finish_long_lane(sv);
    for (int i = 0; i < 100 && atomic_load(&sv->active) > 0; i++)
        nanosleep(&tick, NULL); /* the resumed answers go out */
    MHD_stop_daemon(d);         /* joins the workers: their cache connections close */
    jobs_stop(sv->jobs);        /* running jobs queued again for the next start */
    wd_stop(sv->wd);
    if (lsock != MHD_INVALID_SOCKET)
        close(lsock);
    cw_stop(sv->writer);
    pthread_key_delete(sv->db_key);
}

/* Open the job store and start its workers (sv->jobs); a store that
   cannot be opened leaves jobs off, with a warning: the rest is served. */
static void start_jobs(server *sv)
{
    const http_config *cfg = sv->cfg;
    char path[4096], why[512];
    size_t n = strlen(cfg->db);
    if (cfg->jobs_db)
        snprintf(path, sizeof path, "%s", cfg->jobs_db);
    else if (n > 3 && strcmp(cfg->db + n - 3, ".db") == 0)
        snprintf(path, sizeof path, "%.*s-jobs.db", (int)(n - 3), cfg->db);
    else
        snprintf(path, sizeof path, "%s-jobs.db", cfg->db);
    jobs_config jc = {path, cfg->job_threads, cfg->max_jobs, cfg->jobs_keep, cfg->job_max_s};
    sv->jobs = jobs_start(&jc, run_job, sv, why, sizeof why);
    if (!sv->jobs)
        fprintf(stderr, "warning: no jobs (\"async\": true is answered 503): %s\n", why);
}

/* A start that failed once the cache writer ran: stop what was started
   (each part may be NULL); returns 1, the exit status. */
static int abandon(server *sv)
{
    jobs_stop(sv->jobs);
    lane_stop(sv->long_lane);
    wd_stop(sv->wd);
    cw_stop(sv->writer);
    pthread_key_delete(sv->db_key);
    mx_free(sv->mx);
    return 1;
}

/* Block the shutdown signals (into *sigs) in every thread started from
   now on; the main thread waits for them.  SIGPIPE is ignored. */
static void block_signals(sigset_t *sigs)
{
    sigemptyset(sigs);
    sigaddset(sigs, SIGINT);
    sigaddset(sigs, SIGTERM);
    pthread_sigmask(SIG_BLOCK, sigs, NULL);
    signal(SIGPIPE, SIG_IGN);
}

/* The metrics of sv's routes and its request ids, seeded with the start
   time; 0, or 1 when out of memory. */
static int start_metrics(server *sv)
{
    struct timespec born;
    clock_gettime(CLOCK_REALTIME, &born);
    rl_ids_init(&sv->ids, (uint64_t)born.tv_sec * 1000000000u + (uint64_t)born.tv_nsec);
    const char *paths[N_ROUTES];
    for (int i = 0; i < N_ROUTES; i++)
        paths[i] = routes[i].path;
    sv->mx = mx_new(paths, N_ROUTES, (double)born.tv_sec + (double)born.tv_nsec / 1e9);
    return sv->mx ? 0 : 1;
}

int http_serve(const http_config *cfg_in)
{
    http_config cfg = *cfg_in;
    if (cfg.max_inflight <= 0)
        cfg.max_inflight = cfg.threads;
    if (cfg.long_threads <= 0)
        cfg.long_threads = cfg.threads;
    if (cfg.long_queue < 0)
        cfg.long_queue = HTTP_LONG_QUEUE_DEFAULT;
    cfg.max_connections = connection_total(cfg.max_connections);
    listen_addr addr;
    /* poll, not epoll: libmicrohttpd 0.9.75's MHD_quiesce_daemon races its
       own epoll workers over the listen socket and can abort the process
       at shutdown ("Failed to remove listen FD from epoll set"); with poll
       the quiesce is a flag and a wake-up through the ITC, which it needs
       with a thread pool.  Suspend and resume: the long lane. */
    unsigned flags =
        MHD_USE_POLL_INTERNAL_THREAD | MHD_USE_ERROR_LOG | MHD_USE_ITC | MHD_ALLOW_SUSPEND_RESUME;
    if (parse_bind(&cfg, &addr, &flags) != 0)
        return 1;

    server sv;
    memset(&sv, 0, sizeof sv);
    sv.cfg = &cfg;
    sv.short_s = cfg.short_lane_ms / 1e3;
    atomic_init(&sv.inflight, 0);
    atomic_init(&sv.active, 0);
    if (start_metrics(&sv) != 0 || pthread_key_create(&sv.db_key, close_thread_cache) != 0) {
        fprintf(stderr, "colimpact: cannot start (out of memory, or pthread_key_create failed)\n");
        mx_free(sv.mx);
        return 1;
    }
    cw_config wc;
    cw_config_default(&wc);
    wc.max_rows = cfg.cache_rows;
    wc.max_bytes = cfg.cache_bytes;
    wc.queue_rows = cfg.cache_queue > 0 ? (size_t)cfg.cache_queue : CW_QUEUE_ROWS;
    sv.writer = NULL;
    sigset_t sigs;
    block_signals(&sigs);
    /* Started after the signals are blocked: the writer thread inherits the
       mask, so sigwait below is the one that takes SIGTERM. */
    if (!(sv.writer = start_cache(cfg.db, &wc))) {
        fprintf(stderr, "colimpact: cannot start the cache writer (out of memory?)\n");
        pthread_key_delete(sv.db_key);
        mx_free(sv.mx);
        return 1;
    }
    /* A slot for every computation that can be under way: the short lane's
       cap and the long lane's running and waiting places. */
    sv.wd = wd_start(cfg.max_inflight + cfg.long_threads + cfg.long_queue, cfg.request_read_s);
    sv.long_lane = sv.wd ? lane_start(cfg.long_threads, cfg.long_queue, LANE_NICE) : NULL;
    if (!sv.long_lane) {
        fprintf(stderr, "colimpact: cannot start the watchdog or the long lane\n");
        return abandon(&sv);
    }

    start_jobs(&sv);
    struct MHD_Daemon *d = MHD_start_daemon(
        flags, (uint16_t)cfg.port, NULL, NULL, on_request, &sv, MHD_OPTION_SOCK_ADDR, &addr.sa,
        MHD_OPTION_THREAD_POOL_SIZE, (unsigned)cfg.threads, MHD_OPTION_CONNECTION_TIMEOUT,
        (unsigned)cfg.conn_timeout_s, MHD_OPTION_CONNECTION_LIMIT, (unsigned)cfg.max_connections,
        MHD_OPTION_PER_IP_CONNECTION_LIMIT, (unsigned)cfg.max_connections_per_ip,
        MHD_OPTION_NOTIFY_COMPLETED, on_completed, &sv, MHD_OPTION_NOTIFY_CONNECTION, on_connection,
        &sv,
        /* The raw request target, before decoding; 0: the library's strict
           mode refuses a missing Host with an HTML page and a space in the
           target with no answer at all; intake() refuses both as JSON. */
        MHD_OPTION_URI_LOG_CALLBACK, on_uri, &sv, MHD_OPTION_STRICT_FOR_CLIENT, 0, MHD_OPTION_END);
    if (!d) {
        fprintf(stderr, "colimpact: cannot listen on %s:%d (%s)\n", cfg.bind, cfg.port,
                strerror(errno));
        return abandon(&sv);
    }
    const union MHD_DaemonInfo *info = MHD_get_daemon_info(d, MHD_DAEMON_INFO_BIND_PORT);
    int port = info ? info->port : cfg.port;
    fprintf(stderr,
            "listening on http://%s%s%s:%d (threads %d, max in flight %d, long lane %d + %d "
            "waiting above %g ms, connections %d, %d per address, db %s)\n",
            strchr(cfg.bind, ':') ? "[" : "", cfg.bind, strchr(cfg.bind, ':') ? "]" : "", port,
            cfg.threads, cfg.max_inflight, cfg.long_threads, cfg.long_queue, cfg.short_lane_ms,
            cfg.max_connections, cfg.max_connections_per_ip, cfg.db);
    fflush(stderr);

    int sig = 0;
    sigwait(&sigs, &sig);
    fprintf(stderr, "colimpact: %s: finishing in-flight requests\n",
            sig == SIGINT ? "SIGINT" : "SIGTERM");
    shut_down(&sv, d);
    mx_free(sv.mx);
    fprintf(stderr, "colimpact: stopped\n");
    return 0;
}
