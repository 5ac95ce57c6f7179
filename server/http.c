/*
 * http.c - libmicrohttpd transport only: routing, body limits, the cap on
 * concurrent solves, one cache connection per worker thread, one log line
 * per request, clean shutdown.  Every answer is the handler's JSON.
 * What is refused before routing (framing, request target, Host, media
 * type) is decided by http_strict.h.
 */
#include "http.h"

#include "analysis.h"
#include "batch.h"
#include "cache.h"
#include "cache_writer.h"
#include "handler.h"
#include "http_strict.h"
#include "jsonw.h"

#include <arpa/inet.h>
#include <errno.h>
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
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define SHUTDOWN_WAIT_S 30 /* longest wait for in-flight requests at shutdown */

enum route { R_NONE, R_HEALTH, R_VERSION, R_SOLVE, R_SWEEP, R_REGIONS, R_CLASSIFY, R_BATCH };

#define WATCHDOG_TICK_MS 10 /* the watchdog's period: a deadline is seen within it */

/* The work budget of one computing request (handler.h hd_budget), watched
   by the watchdog thread: its deadline, and its client's socket. */
typedef struct {
    pthread_mutex_t mu; /* in_use and fd against the watchdog */
    int in_use;
    int fd; /* the client's socket, -1 unknown */
    hd_budget b;
} budget_slot;

/* Per-server state shared by the worker threads (owned by http_serve). */
typedef struct {
    const http_config *cfg;
    pthread_key_t db_key; /* this thread's cache connection */
    cache_writer *writer; /* commits every thread's puts (cache_writer.h) */
    atomic_int inflight;  /* solves computing now (the 503 cap) */
    atomic_int active;    /* requests from first callback to completion */
    budget_slot *slots;   /* max_inflight of them: one per computing request */
    int n_slots;
    atomic_int stop; /* the watchdog's */
} server;

/* Per-request state, from the first callback to the completion notice. */
typedef struct {
    enum route route;
    int started; /* the first handler call (headers only) is done */
    int method_ok;
    int bad_media; /* a POST body not declared JSON: the 415 in media */
    int too_large;
    int answered; /* a response is queued (413 on the headers) */
    char *body;
    size_t len, cap;
    double t0;
    uintptr_t target_end; /* where the raw target's string ends (on_uri) */
    hs_refusal early;     /* refused before routing, answered at once */
    hs_refusal media;
} request;

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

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
    cfg->max_connections = 1024;
    cfg->max_request_s = HTTP_MAX_REQUEST_S_DEFAULT;
}

static enum route route_of(const char *url, const char **allow)
{
    static const struct {
        const char *path, *allow;
        enum route r;
    } table[] = {
        {"/healthz", "GET, HEAD", R_HEALTH}, {"/v1/version", "GET, HEAD", R_VERSION},
        {"/v1/solve", "POST", R_SOLVE},      {"/v1/regions", "POST", R_REGIONS},
        {"/v1/sweep", "POST", R_SWEEP},      {"/v1/classify", "GET, HEAD", R_CLASSIFY},
        {"/v1/batch", "POST", R_BATCH},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(url, table[i].path) == 0) {
            *allow = table[i].allow;
            return table[i].r;
        }
    *allow = NULL;
    return R_NONE;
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

static void log_line(const char *method, const char *url, int status, double ms, hd_cache_state cs)
{
    char when[32];
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
    const char *c = cs == HD_CACHE_HIT            ? "hit"
                    : cs == HD_CACHE_MISS         ? "miss"
                    : cs == HD_CACHE_WRITE_FAILED ? "miss(write-failed)"
                                                  : "-";
    fprintf(stderr, "%s %s %s %d %.3fms %s\n", when, method, url, status, ms, c);
}

/* Queue body (malloc'd, taken over) as a JSON answer. */
static enum MHD_Result answer(struct MHD_Connection *conn, int status, char *body,
                              const char *ctype, const char *hdr, const char *val, const char *hdr2,
                              const char *val2)
{
    if (!body)
        return MHD_NO;
    struct MHD_Response *r =
        MHD_create_response_from_buffer_with_free_callback(strlen(body), body, free);
    if (!r) {
        free(body);
        return MHD_NO;
    }
    MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, ctype);
    if (hdr)
        MHD_add_response_header(r, hdr, val);
    if (hdr2)
        MHD_add_response_header(r, hdr2, val2);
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
    return hd_format_from_accept(a) == HD_FORMAT_CSV ? HD_ACCEPT_CSV : HD_ACCEPT_JSON;
}

static long long mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long long)ts.tv_sec * 1000000LL + ts.tv_nsec / 1000;
}

/* A free slot for a computation on conn, bound to this thread (NULL if none
   is free: then no budget applies; the in-flight cap keeps one free). */
static budget_slot *budget_begin(server *sv, struct MHD_Connection *conn)
{
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
    for (int i = 0; i < sv->n_slots; i++) {
        budget_slot *s = &sv->slots[i];
        pthread_mutex_lock(&s->mu);
        if (!s->in_use) {
            int max = sv->cfg->max_request_s;
            s->in_use = 1;
            s->fd = ci ? ci->connect_fd : -1;
            s->b.max_seconds = max;
            s->b.limit_s = max;
            s->b.estimated = 0.0;
            s->b.start_us = mono_us();
            atomic_store(&s->b.cancel, 0);
            atomic_store(&s->b.deadline_us, max > 0 ? s->b.start_us + max * 1000000LL : 0);
            pthread_mutex_unlock(&s->mu);
            hd_budget_bind(&s->b);
            return s;
        }
        pthread_mutex_unlock(&s->mu);
    }
    return NULL;
}

/* The end of the computation: the slot is free again; a cancelled one is
   logged (why, after how long). */
static void budget_end(budget_slot *s, const char *method, const char *url, int status)
{
    if (!s)
        return;
    hd_budget_bind(NULL);
    pthread_mutex_lock(&s->mu);
    int why = atomic_load(&s->b.cancel);
    double ms = (double)(mono_us() - s->b.start_us) / 1e3;
    s->in_use = 0;
    pthread_mutex_unlock(&s->mu);
    if (why == 2)
        fprintf(stderr, "%s %s: client disconnected: computation cancelled after %.1f ms (%d)\n",
                method, url, ms, status);
    else if (why == 1 && status == 503)
        fprintf(stderr, "%s %s: deadline of %g s passed: computation cancelled after %.1f ms\n",
                method, url, s->b.limit_s, ms);
}

/* 1 when the peer has closed the connection (EOF or an error on it).  The
   request body is read in full before the computation starts, so there is
   nothing to read unless the client has gone or pipelines (then not gone). */
static int client_gone(int fd)
{
    struct pollfd p = {fd, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0)
        return 0;
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL))
        return 1;
    char c;
    ssize_t n = recv(fd, &c, 1, MSG_PEEK | MSG_DONTWAIT);
    return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
}

/* The watchdog: every WATCHDOG_TICK_MS, a computation past its deadline or
   whose client went away gets its cancel flag set (the core stops within
   CI_CANCEL_EVERY steps).  The handler runs in the connection's thread,
   which cannot see the disconnect itself until it answers. */
static void *watchdog(void *arg)
{
    server *sv = arg;
    struct timespec tick = {0, WATCHDOG_TICK_MS * 1000000L};
    while (!atomic_load(&sv->stop)) {
        long long now = mono_us();
        for (int i = 0; i < sv->n_slots; i++) {
            budget_slot *s = &sv->slots[i];
            pthread_mutex_lock(&s->mu);
            if (s->in_use && atomic_load(&s->b.cancel) == 0) {
                long long d = atomic_load(&s->b.deadline_us);
                if (d > 0 && now >= d)
                    atomic_store(&s->b.cancel, 1);
                else if (s->fd >= 0 && client_gone(s->fd))
                    atomic_store(&s->b.cancel, 2);
            }
            pthread_mutex_unlock(&s->mu);
        }
        nanosleep(&tick, NULL);
    }
    return NULL;
}

static enum MHD_Result dispatch(server *sv, struct MHD_Connection *conn, const char *url,
                                const char *method, request *rq)
{
    const char *allow = NULL;
    enum route r = route_of(url, &allow);
    hd_cache_state cs = HD_CACHE_NONE;
    int status;
    char *body;
    const char *h1 = NULL, *v1 = NULL, *h2 = NULL, *v2 = NULL;
    char retry[16];
    int svg = 0;
    const char *ctype = NULL;

    if (rq->early.status) { /* the framing or the target: nothing to route */
        status = rq->early.status;
        body = hd_error_body(rq->early.code, rq->early.message, rq->early.field);
        h1 = MHD_HTTP_HEADER_CONNECTION;
        v1 = "close";
    } else if (r == R_NONE) {
        status = 404;
        body = hd_error_body("not_found", "no such endpoint", "path");
    } else if (!rq->method_ok) {
        status = 405;
        body = hd_error_body("method_not_allowed", "method not allowed here (see Allow)", "method");
        h1 = MHD_HTTP_HEADER_ALLOW;
        v1 = allow;
    } else if (rq->bad_media) { /* RFC 9110 15.5.16: say what would be accepted */
        status = rq->media.status;
        body = hd_error_body(rq->media.code, rq->media.message, rq->media.field);
        h1 = "Accept-Post";
        v1 = "application/json, application/*+json";
    } else if (rq->too_large) {
        status = 413;
        body = hd_error_body("too_large", "the request body exceeds 1 MiB", "body");
    } else if (r == R_HEALTH) {
        status = 200;
        body = health_body(sv);
    } else if (r == R_VERSION) {
        status = 200;
        body = dup_str("{\"service\":\"" CI_VERSION
                       "\",\"api\":\"v1\",\"models\":{\"linear\":\"" CI_MODEL_VERSION_LINEAR
                       "\",\"first_order\":\"" CI_MODEL_VERSION_FO
                       "\",\"fe\":\"" CI_MODEL_VERSION_FE "\"}}");
    } else {
        int n = atomic_fetch_add(&sv->inflight, 1);
        if (n >= sv->cfg->max_inflight) {
            atomic_fetch_sub(&sv->inflight, 1);
            status = 503;
            body = hd_error_body("overloaded", "too many solves in progress; retry shortly", NULL);
            snprintf(retry, sizeof retry, "%d", 1);
            h1 = MHD_HTTP_HEADER_RETRY_AFTER;
            v1 = retry;
        } else {
            hd_reply rep = {500, NULL, NULL};
            budget_slot *bs = budget_begin(sv, conn);
            if (r == R_BATCH) /* one worker, items in order, each through the cache */
                hd_batch(rq->body ? rq->body : "", rq->len, thread_cache(sv), &rep, NULL, NULL);
            else if (r == R_SWEEP) /* one worker: the pool's other threads serve the rest */
                hd_sweep_as(rq->body ? rq->body : "", rq->len, 1, accept_of(conn), &rep);
            else if (r == R_CLASSIFY) {
                static const char *const keys[5] = {"m", "v", "e", "alpha", "N"};
                const char *q[5];
                for (int k = 0; k < 5; k++)
                    q[k] = MHD_lookup_connection_value(conn, MHD_GET_ARGUMENT_KIND, keys[k]);
                hd_classify(q, hd_threads(), thread_cache(sv), &rep, &cs);
            } else if (r == R_REGIONS) /* every core: a map is costly once, then cached */
                hd_regions(rq->body ? rq->body : "", rq->len, hd_threads(), thread_cache(sv), &rep,
                           &cs, &svg);
            else
                hd_solve_as(rq->body ? rq->body : "", rq->len, thread_cache(sv), accept_of(conn),
                            &rep, &cs);
            budget_end(bs, method, url, rep.http_status);
            atomic_fetch_sub(&sv->inflight, 1);
            status = rep.http_status;
            body = rep.body;
            ctype = rep.content_type;
            if (cs == HD_CACHE_HIT || cs == HD_CACHE_MISS || cs == HD_CACHE_WRITE_FAILED) {
                h2 = "X-Cache";
                v2 = cs == HD_CACHE_HIT ? "hit" : "miss";
            }
        }
    }
    if (!body) { /* out of memory even for the error text */
        status = 500;
        body = dup_str("{\"error\":{\"code\":\"internal\",\"message\":\"out of memory\","
                       "\"field\":null}}");
    }
    log_line(method, url, status, now_ms() - rq->t0, cs);
    if (svg && status == 200)
        ctype = "image/svg+xml";
    return answer(conn, status, body, ctype ? ctype : "application/json", h1, v1, h2, v2);
}

/* A request's state, counted in sv->active until on_completed. */
static request *new_request(server *sv)
{
    request *rq = calloc(1, sizeof *rq);
    if (rq) {
        atomic_fetch_add(&sv->active, 1);
        rq->t0 = now_ms();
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
    (void)conn;
    request *rq = new_request(cls);
    if (rq) {
        size_t n = strlen(uri);
        hs_check_target(uri, n, &rq->early);
        rq->target_end = (uintptr_t)uri + n;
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
static int intake(struct MHD_Connection *conn, const char *url, const char *method,
                  const char *version, request *rq)
{
    rq->started = 1;
    hs_headers h;
    memset(&h, 0, sizeof h);
    MHD_get_connection_values(conn, MHD_HEADER_KIND, count_header, &h);
    if (!rq->early.status && target_cut(rq, version))
        hs_refuse_nul_target(&rq->early);
    if (!rq->early.status)
        hs_check_headers(&h, strcmp(version, MHD_HTTP_VERSION_1_0) == 0, &rq->early);
    if (rq->early.status)
        return 1;
    const char *allow = NULL;
    rq->route = route_of(url, &allow);
    rq->method_ok = allow && method_allowed(allow, method);
    if (rq->method_ok && strcmp(allow, "POST") == 0)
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
        if (intake(conn, url, method, version, rq)) {
            rq->answered = 1;
            return dispatch(sv, conn, url, method, rq);
        }
        return MHD_YES;
    }
    if (rq->answered) { /* discard what still arrives */
        *upload_size = 0;
        return MHD_YES;
    }
    if (*upload_size > 0) {
        if (!rq->too_large && rq->method_ok && !rq->bad_media &&
            (rq->route == R_SOLVE || rq->route == R_SWEEP || rq->route == R_REGIONS ||
             rq->route == R_BATCH)) {
            if (rq->len + *upload_size > HD_MAX_BODY) {
                rq->too_large = 1;
                free(rq->body);
                rq->body = NULL;
                rq->len = 0;
            } else {
                if (rq->len + *upload_size + 1 > rq->cap) {
                    size_t cap = rq->cap ? rq->cap : 4096;
                    while (cap < rq->len + *upload_size + 1)
                        cap *= 2;
                    char *nb = realloc(rq->body, cap);
                    if (!nb)
                        return MHD_NO;
                    rq->body = nb;
                    rq->cap = cap;
                }
                memcpy(rq->body + rq->len, upload, *upload_size);
                rq->len += *upload_size;
                rq->body[rq->len] = '\0';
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
    (void)conn;
    (void)toe;
    request *rq = *con_cls;
    if (rq) {
        free(rq->body);
        free(rq);
        *con_cls = NULL;
        atomic_fetch_sub(&sv->active, 1);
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

static void budget_slots_free(server *sv)
{
    for (int i = 0; i < sv->n_slots; i++)
        pthread_mutex_destroy(&sv->slots[i].mu);
    free(sv->slots);
    sv->slots = NULL;
}

/* n slots (one per computation the in-flight cap lets run) and the watchdog. */
static int budget_start(server *sv, int n, pthread_t *wd)
{
    sv->n_slots = n;
    sv->slots = calloc((size_t)n, sizeof *sv->slots);
    if (!sv->slots)
        return -1;
    for (int i = 0; i < n; i++) {
        pthread_mutex_init(&sv->slots[i].mu, NULL);
        sv->slots[i].fd = -1;
        atomic_init(&sv->slots[i].b.cancel, 0);
        atomic_init(&sv->slots[i].b.deadline_us, 0);
    }
    if (pthread_create(wd, NULL, watchdog, sv) != 0) {
        budget_slots_free(sv);
        return -1;
    }
    return 0;
}

static void budget_stop(server *sv, pthread_t wd)
{
    atomic_store(&sv->stop, 1);
    pthread_join(wd, NULL);
    budget_slots_free(sv);
}

int http_serve(const http_config *cfg_in)
{
    http_config cfg = *cfg_in;
    if (cfg.max_inflight <= 0)
        cfg.max_inflight = cfg.threads;
    union {
        struct sockaddr sa;
        struct sockaddr_in in4;
        struct sockaddr_in6 in6;
    } addr;
    memset(&addr, 0, sizeof addr);
    /* ITC: MHD_quiesce_daemon needs it with a thread pool. */
    unsigned flags = MHD_USE_AUTO_INTERNAL_THREAD | MHD_USE_ERROR_LOG | MHD_USE_ITC;
    if (inet_pton(AF_INET, cfg.bind, &addr.in4.sin_addr) == 1) {
        addr.in4.sin_family = AF_INET;
        addr.in4.sin_port = htons((uint16_t)cfg.port);
    } else if (inet_pton(AF_INET6, cfg.bind, &addr.in6.sin6_addr) == 1) {
        addr.in6.sin6_family = AF_INET6;
        addr.in6.sin6_port = htons((uint16_t)cfg.port);
        flags |= MHD_USE_IPv6;
    } else {
        fprintf(stderr, "colimpact: --bind %s is not an IPv4 or IPv6 address\n", cfg.bind);
        return 1;
    }

    server sv;
    sv.cfg = &cfg;
    atomic_init(&sv.inflight, 0);
    atomic_init(&sv.active, 0);
    atomic_init(&sv.stop, 0);
    if (pthread_key_create(&sv.db_key, close_thread_cache) != 0) {
        fprintf(stderr, "colimpact: pthread_key_create failed\n");
        return 1;
    }
    cw_config wc;
    cw_config_default(&wc);
    wc.max_rows = cfg.cache_rows;
    wc.max_bytes = cfg.cache_bytes;
    wc.queue_rows = cfg.cache_queue > 0 ? (size_t)cfg.cache_queue : CW_QUEUE_ROWS;
    sv.writer = NULL;
    /* Block the shutdown signals in every thread; the main thread waits. */
    sigset_t sigs;
    sigemptyset(&sigs);
    sigaddset(&sigs, SIGINT);
    sigaddset(&sigs, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &sigs, NULL);
    signal(SIGPIPE, SIG_IGN);
    /* Started after the signals are blocked: the writer thread inherits the
       mask, so sigwait below is the one that takes SIGTERM. */
    if (!(sv.writer = start_cache(cfg.db, &wc))) {
        fprintf(stderr, "colimpact: cannot start the cache writer (out of memory?)\n");
        pthread_key_delete(sv.db_key);
        return 1;
    }
    pthread_t wd;
    if (budget_start(&sv, cfg.max_inflight, &wd) != 0) {
        fprintf(stderr, "colimpact: cannot start the watchdog\n");
        cw_stop(sv.writer);
        pthread_key_delete(sv.db_key);
        return 1;
    }

    struct MHD_Daemon *d = MHD_start_daemon(
        flags, (uint16_t)cfg.port, NULL, NULL, on_request, &sv, MHD_OPTION_SOCK_ADDR, &addr.sa,
        MHD_OPTION_THREAD_POOL_SIZE, (unsigned)cfg.threads, MHD_OPTION_CONNECTION_TIMEOUT,
        (unsigned)cfg.conn_timeout_s, MHD_OPTION_CONNECTION_LIMIT, (unsigned)cfg.max_connections,
        MHD_OPTION_NOTIFY_COMPLETED, on_completed, &sv,
        /* The raw request target, before decoding; 0: the library's strict
           mode refuses a missing Host with an HTML page and a space in the
           target with no answer at all; intake() refuses both as JSON. */
        MHD_OPTION_URI_LOG_CALLBACK, on_uri, &sv, MHD_OPTION_STRICT_FOR_CLIENT, 0, MHD_OPTION_END);
    if (!d) {
        fprintf(stderr, "colimpact: cannot listen on %s:%d (%s)\n", cfg.bind, cfg.port,
                strerror(errno));
        budget_stop(&sv, wd);
        cw_stop(sv.writer);
        pthread_key_delete(sv.db_key);
        return 1;
    }
    const union MHD_DaemonInfo *info = MHD_get_daemon_info(d, MHD_DAEMON_INFO_BIND_PORT);
    int port = info ? info->port : cfg.port;
    fprintf(stderr, "listening on http://%s%s%s:%d (threads %d, max in flight %d, db %s)\n",
            strchr(cfg.bind, ':') ? "[" : "", cfg.bind, strchr(cfg.bind, ':') ? "]" : "", port,
            cfg.threads, cfg.max_inflight, cfg.db);
    fflush(stderr);

    int sig = 0;
    sigwait(&sigs, &sig);
    fprintf(stderr, "colimpact: %s: finishing in-flight requests\n",
            sig == SIGINT ? "SIGINT" : "SIGTERM");
    /* Stop accepting, let every request in progress be answered and sent
       (MHD_stop_daemon alone would drop queued answers), then stop. */
    MHD_socket lsock = MHD_quiesce_daemon(d);
    struct timespec tick = {0, 10 * 1000 * 1000};
    for (int i = 0; i < 100 * SHUTDOWN_WAIT_S && atomic_load(&sv.active) > 0; i++)
        nanosleep(&tick, NULL);
    if (atomic_load(&sv.active) > 0)
        fprintf(stderr, "colimpact: %d requests still open after %d s; closing them\n",
                atomic_load(&sv.active), SHUTDOWN_WAIT_S);
    MHD_stop_daemon(d); /* joins the workers: their cache connections close */
    budget_stop(&sv, wd);
    if (lsock != MHD_INVALID_SOCKET)
        close(lsock);
    cw_stop(sv.writer); /* commits every answer still queued */
    pthread_key_delete(sv.db_key);
    fprintf(stderr, "colimpact: stopped\n");
    return 0;
}
