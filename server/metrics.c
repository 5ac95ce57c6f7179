/*
 * metrics.c - the server's counters and their text exposition (metrics.h).
 */
#include "metrics.h"

#include "strbuf.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>

/* Statuses 100..599 are counted one by one. */
enum { MX_STATUS_MIN = 100, MX_STATUSES = 500 };

/* The buckets' upper bounds as written, and in nanoseconds (the last,
   +Inf, has none). */
static const char *const bucket_le[MX_BUCKETS] = {
    "0.0005", "0.001", "0.0025", "0.005", "0.01", "0.025", "0.05", "0.1",
    "0.25",   "0.5",   "1",      "2.5",   "5",    "10",    "30",   "+Inf"};
static const double bucket_s[MX_BUCKETS - 1] = {
    0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30};

static const char *const refusal_names[MX_REFUSALS] = {
    "bad_request", "protocol",     "not_found", "method_not_allowed", "too_large", "media_type",
    "budget",      "unanswerable", "busy",      "long_lane_full",     "deadline",  "client_gone",
    "internal",    "other"};

struct metrics {
    const char **paths;      /* the endpoints' names (the strings borrowed) */
    int n;                   /* endpoints; index n is "other" */
    double start_s;          /* process start, seconds since the epoch */
    atomic_ullong *requests; /* [(n + 1) * MX_STATUSES] */
    atomic_ullong *buckets;  /* [(n + 1) * MX_BUCKETS], each bucket's own count */
    atomic_ullong *sum_ns;   /* [n + 1] */
    atomic_ullong refusals[MX_REFUSALS];
    atomic_ullong solves[HD_NOTE_MODELS];
    atomic_ullong hits, misses;
};

const char *mx_refusal_name(mx_refusal r)
{
    return r >= 0 && r < MX_REFUSALS ? refusal_names[r] : "other";
}

static atomic_ullong *counters(size_t n)
{
    atomic_ullong *c = malloc(n * sizeof *c);
    for (size_t i = 0; c && i < n; i++)
        atomic_init(&c[i], 0);
    return c;
}

metrics *mx_new(const char *const *paths, int n, double start_s)
{
    metrics *m = calloc(1, sizeof *m);
    if (!m || n < 0)
        return m ? (free(m), NULL) : NULL;
    m->paths = malloc(((size_t)n + 1) * sizeof *m->paths);
    for (int i = 0; m->paths && i < n; i++)
        m->paths[i] = paths[i];
    m->n = n;
    m->start_s = start_s;
    size_t e = (size_t)n + 1;
    m->requests = counters(e * MX_STATUSES);
    m->buckets = counters(e * MX_BUCKETS);
    m->sum_ns = counters(e);
    for (int i = 0; i < MX_REFUSALS; i++)
        atomic_init(&m->refusals[i], 0);
    for (int i = 0; i < HD_NOTE_MODELS; i++)
        atomic_init(&m->solves[i], 0);
    atomic_init(&m->hits, 0);
    atomic_init(&m->misses, 0);
    if (!m->paths || !m->requests || !m->buckets || !m->sum_ns) {
        mx_free(m);
        return NULL;
    }
    return m;
}

void mx_free(metrics *m)
{
    if (!m)
        return;
    free(m->paths);
    free(m->requests);
    free(m->buckets);
    free(m->sum_ns);
    free(m);
}

static void add(atomic_ullong *c, unsigned long long v)
{
    atomic_fetch_add_explicit(c, v, memory_order_relaxed);
}

static unsigned long long get(atomic_ullong *c)
{
    return atomic_load_explicit(c, memory_order_relaxed);
}

void mx_request(metrics *m, int endpoint, int status, double seconds)
{
    if (!m)
        return;
    size_t e = endpoint >= 0 && endpoint < m->n ? (size_t)endpoint : (size_t)m->n;
    if (status >= MX_STATUS_MIN && status < MX_STATUS_MIN + MX_STATUSES)
        add(&m->requests[e * MX_STATUSES + (size_t)(status - MX_STATUS_MIN)], 1);
    if (!(seconds >= 0.0)) /* NaN too */
        seconds = 0.0;
    int b = 0;
    while (b < MX_BUCKETS - 1 && seconds > bucket_s[b])
        b++;
    add(&m->buckets[e * MX_BUCKETS + (size_t)b], 1);
    add(&m->sum_ns[e], (unsigned long long)llround(fmin(seconds, 1e9) * 1e9));
}

void mx_refused(metrics *m, mx_refusal r)
{
    if (m && r >= 0 && r < MX_REFUSALS)
        add(&m->refusals[r], 1);
}

void mx_noted(metrics *m, const hd_note *n)
{
    if (!m || !n)
        return;
    for (int i = 0; i < HD_NOTE_MODELS; i++)
        if (n->solves[i] > 0)
            add(&m->solves[i], (unsigned long long)n->solves[i]);
    if (n->cache_hits > 0)
        add(&m->hits, (unsigned long long)n->cache_hits);
    if (n->cache_misses > 0)
        add(&m->misses, (unsigned long long)n->cache_misses);
}

/* ---------------------------------------------------------------- writing */

static void head(strbuf *b, const char *name, const char *type, const char *help)
{
    sb_printf(b, "# HELP %s %s\n# TYPE %s %s\n", name, help, name, type);
}

/* A label value as the format escapes it (backslash, quote, newline). */
static void label_value(strbuf *b, const char *v)
{
    for (; *v; v++) {
        if (*v == '\\' || *v == '"')
            sb_putc(b, '\\');
        if (*v == '\n')
            sb_puts(b, "\\n");
        else
            sb_putc(b, *v);
    }
}

static void one(strbuf *b, const char *name, const char *type, const char *help, double v)
{
    head(b, name, type, help);
    sb_printf(b, "%s ", name);
    sb_number(b, v);
    sb_putc(b, '\n');
}

static const char *endpoint_of(const metrics *m, int e)
{
    return e < m->n ? m->paths[e] : "other";
}

static void write_requests(strbuf *b, metrics *m)
{
    head(b, "colimpact_requests_total", "counter",
         "HTTP answers sent, by endpoint (\"other\": no such path) and status code.");
    for (int e = 0; e <= m->n; e++)
        for (int s = 0; s < MX_STATUSES; s++) {
            unsigned long long v = get(&m->requests[(size_t)e * MX_STATUSES + (size_t)s]);
            if (v == 0)
                continue;
            sb_puts(b, "colimpact_requests_total{endpoint=\"");
            label_value(b, endpoint_of(m, e));
            sb_printf(b, "\",code=\"%d\"} %llu\n", s + MX_STATUS_MIN, v);
        }
}

static void write_histogram(strbuf *b, metrics *m)
{
    head(b, "colimpact_request_duration_seconds", "histogram",
         "Seconds from a request's arrival to its answer being queued, by endpoint.");
    for (int e = 0; e <= m->n; e++) {
        unsigned long long total = 0;
        for (int i = 0; i < MX_BUCKETS; i++) {
            total += get(&m->buckets[(size_t)e * MX_BUCKETS + (size_t)i]);
            sb_puts(b, "colimpact_request_duration_seconds_bucket{endpoint=\"");
            label_value(b, endpoint_of(m, e));
            sb_printf(b, "\",le=\"%s\"} %llu\n", bucket_le[i], total);
        }
        sb_puts(b, "colimpact_request_duration_seconds_sum{endpoint=\"");
        label_value(b, endpoint_of(m, e));
        sb_puts(b, "\"} ");
        sb_number(b, (double)get(&m->sum_ns[e]) / 1e9);
        sb_puts(b, "\ncolimpact_request_duration_seconds_count{endpoint=\"");
        label_value(b, endpoint_of(m, e));
        sb_printf(b, "\"} %llu\n", total);
    }
}

static void write_counts(strbuf *b, metrics *m)
{
    head(b, "colimpact_solves_total", "counter",
         "Solves computed, by the model that answered (solve requests and batch items, sweep "
         "points, range samples, and the first-order solves of maps, boundaries, designs and "
         "classification).");
    for (int i = 0; i < HD_NOTE_MODELS; i++)
        sb_printf(b, "colimpact_solves_total{model=\"%s\"} %llu\n",
                  ci_model_name((ci_model)(i + (int)CI_MODEL_LINEAR)), get(&m->solves[i]));
    head(b, "colimpact_refusals_total", "counter",
         "Answers other than 2xx, by reason (each such answer has one).");
    for (int r = 0; r < MX_REFUSALS; r++)
        sb_printf(b, "colimpact_refusals_total{reason=\"%s\"} %llu\n", refusal_names[r],
                  get(&m->refusals[r]));
    one(b, "colimpact_cache_hits_total", "counter", "Answers found in the cache.",
        (double)get(&m->hits));
    one(b, "colimpact_cache_misses_total", "counter",
        "Answers computed and offered to the cache (a lookup that found nothing).",
        (double)get(&m->misses));
}

static void lane_pair(strbuf *b, const char *name, const char *help, int s, int l)
{
    head(b, name, "gauge", help);
    sb_printf(b, "%s{lane=\"short\"} %d\n%s{lane=\"long\"} %d\n", name, s, name, l);
}

static void write_gauges(strbuf *b, const mx_gauges *g)
{
    one(b, "colimpact_cache_write_drops_total", "counter",
        "Answers not stored: the cache writer's queue was full.", (double)g->writes_dropped);
    one(b, "colimpact_cache_write_failures_total", "counter",
        "Answers lost to failed cache transactions.", (double)g->writes_failed);
    one(b, "colimpact_cache_writes_total", "counter", "Answers committed to the cache.",
        (double)g->writes_committed);
    one(b, "colimpact_cache_write_queue", "gauge", "Answers waiting for the cache writer.",
        (double)g->writes_queued);
    one(b, "colimpact_cache_enabled", "gauge", "1 while the cache is on, 0 while it is off.",
        g->cache_on ? 1.0 : 0.0);
    if (g->cache_rows >= 0)
        one(b, "colimpact_cache_rows", "gauge",
            "Rows in the cache, as of the writer's last commit.", (double)g->cache_rows);
    if (g->cache_bytes >= 0)
        one(b, "colimpact_cache_bytes", "gauge",
            "Stored bytes (keys and compressed bodies), as of the writer's last commit.",
            (double)g->cache_bytes);
    lane_pair(b, "colimpact_lane_in_flight", "Requests computing now, by lane.", g->short_in_flight,
              g->long_running);
    lane_pair(b, "colimpact_lane_in_flight_limit",
              "Requests that may compute at once, by lane (short: --max-inflight, long: "
              "--long-threads).",
              g->short_limit, g->long_threads);
    lane_pair(b, "colimpact_lane_queue_depth",
              "Requests waiting to compute, by lane (the short lane has no queue).", 0,
              g->long_waiting);
    lane_pair(b, "colimpact_lane_queue_limit",
              "Places to wait, by lane (short: none; long: --long-queue).", 0, g->long_queue);
    one(b, "colimpact_requests_in_progress", "gauge",
        "Requests from their arrival to the end of their answer, this one included.",
        (double)g->requests_open);
    if (g->jobs_on) {
        one(b, "colimpact_jobs_queued", "gauge", "Long jobs waiting for a job worker.",
            (double)g->jobs_queued);
        one(b, "colimpact_jobs_running", "gauge", "Long jobs running now.",
            (double)g->jobs_running);
    }
}

char *mx_render(metrics *m, const mx_gauges *g)
{
    strbuf b = STRBUF_INIT;
    sb_reserve(&b, 16384);
    head(&b, "colimpact_build_info", "gauge",
         "The service and model versions (part of every cache key); always 1.");
    sb_puts(&b, "colimpact_build_info{version=\"" CI_VERSION
                "\",api=\"v1\",linear=\"" CI_MODEL_VERSION_LINEAR
                "\",first_order=\"" CI_MODEL_VERSION_FO "\",fe=\"" CI_MODEL_VERSION_FE "\"} 1\n");
    one(&b, "process_start_time_seconds", "gauge",
        "Start time of the process since the Unix epoch, seconds.", m->start_s);
    write_requests(&b, m);
    write_histogram(&b, m);
    write_counts(&b, m);
    write_gauges(&b, g);
    return sb_finish(&b);
}
