/*
 * serve_config.c - the options of `colimpact serve` as one table
 * (serve_config.h): parsed from the environment and the flags, and
 * written as the help.
 */
#include "serve_config.h"

#include "colimpact/colimpact.h"
#include "http_nice.h"

#include <errno.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

typedef enum {
    SC_STRING, /* const char * */
    SC_INT,    /* int in [lo, hi] */
    SC_LONG,   /* long in [lo, hi] */
    SC_MIB,    /* long long bytes, given as whole MiB in [lo, hi] */
    SC_MS,     /* double milliseconds in [lo, hi] */
    SC_FORMAT, /* int: 0 "text", 1 "json" */
    SC_ORIGINS /* the cors_origin lists: repeatable, each a comma-separated list */
} sc_kind;

typedef struct {
    const char *flag, *env, *meta;
    sc_kind kind;
    long lo, hi;
    size_t at;        /* offsetof the field in http_config */
    const char *dflt; /* the default as said (NULL: the value http_config_default gives) */
    const char *help; /* what it means */
} sc_option;

#define AT(f) offsetof(http_config, f)

static const sc_option options[] = {
    {"--bind", "COLIMPACT_BIND", "ADDR", SC_STRING, 0, 0, AT(bind), NULL,
     "listen address, an IPv4 or IPv6 literal"},
    {"--port", "COLIMPACT_PORT", "N", SC_INT, 0, 65535, AT(port), NULL,
     "TCP port; 0 picks a free one (the \"listening on\" line says which)"},
    {"--db", "COLIMPACT_DB", "FILE", SC_STRING, 0, 0, AT(db), NULL,
     "the SQLite cache file (made when missing)"},
    {"--threads", "COLIMPACT_THREADS", "N", SC_INT, 1, 64, AT(threads), NULL,
     "worker threads (default: the cores of this machine)"},
    {"--max-inflight", "COLIMPACT_MAX_INFLIGHT", "N", SC_INT, 1, 4096, AT(max_inflight),
     "= --threads", "short-lane solves at once; more are answered 503 with Retry-After"},
    {"--long-threads", "COLIMPACT_LONG_THREADS", "N", SC_INT, 1, 64, AT(long_threads),
     "= --threads", "the long lane's workers"},
    {"--long-queue", "COLIMPACT_LONG_QUEUE", "N", SC_INT, 0, 4096, AT(long_queue), NULL,
     "long requests waiting for a worker; when all are taken a long request is answered 503 "
     "with Retry-After at once"},
    {"--short-lane-ms", "COLIMPACT_SHORT_LANE_MS", "X", SC_MS, 0, 10000000, AT(short_lane_ms), NULL,
     "work estimated above X ms runs in the long lane, so that it never holds a thread that "
     "cheap requests (health, cache hits, small solves) need"},
    {"--max-request-seconds", "COLIMPACT_MAX_REQUEST_SECONDS", "N", SC_INT, 0,
     (long)CI_MAX_SECONDS_MAX, AT(max_request_s), NULL,
     "work budget of one request (0 = none): refused before any work when its estimate is "
     "over (422 limit_exceeded), stopped at the deadline (503 deadline_exceeded); a client that "
     "leaves stops its work"},
    {"--cache-rows", "COLIMPACT_CACHE_ROWS", "N", SC_LONG, 1, 100000000L, AT(cache_rows), NULL,
     "rows kept in the cache; past it the oldest are evicted"},
    {"--cache-mb", "COLIMPACT_CACHE_MB", "N", SC_MIB, 1, 16L * 1024 * 1024, AT(cache_bytes), NULL,
     "MiB of keys and compressed bodies kept; past it the oldest rows are evicted"},
    {"--cache-queue", "COLIMPACT_CACHE_QUEUE", "N", SC_INT, 1, 1000000L, AT(cache_queue), NULL,
     "answers waiting to be written to the cache, at most (more are served but not cached)"},
    {"--max-connections", "COLIMPACT_MAX_CONNECTIONS", "N", SC_INT, 1, 1000000L,
     AT(max_connections), "8192, or what the open-file limit allows", "connections open at once"},
    {"--max-connections-per-ip", "COLIMPACT_MAX_CONNECTIONS_PER_IP", "N", SC_INT, 0, 1000000L,
     AT(max_connections_per_ip), NULL, "connections open at once from one address (0 = no limit)"},
    {"--request-read-seconds", "COLIMPACT_REQUEST_READ_SECONDS", "N", SC_INT, 0, 3600,
     AT(request_read_s), NULL,
     "a request's headers and body must arrive within N s of the connection's start or of its "
     "previous answer (0 = no limit); then the connection is closed"},
    {"--idle-answer-seconds", "COLIMPACT_IDLE_ANSWER_SECONDS", "N", SC_INT, 1, 3600,
     AT(conn_timeout_s), NULL,
     "an answer the client does not read for N s is dropped with its connection"},
    {"--log-format", "COLIMPACT_LOG_FORMAT", "text|json", SC_FORMAT, 0, 1, AT(log_json), NULL,
     "the request log on stderr, one line per answer: text, or json (one object a line)"},
    {"--cors-origin", "COLIMPACT_CORS_ORIGIN", "ORIGINS", SC_ORIGINS, 0, 0, AT(cors_origin),
     "none (CORS off)",
     "web pages of these origins (scheme://host[:port], comma-separated, the flag repeatable) "
     "may call the service from a browser: their requests get Access-Control-Allow-Origin and "
     "OPTIONS preflights a 204; * lets a page of any origin read every answer (the service "
     "has no credentials to leak, but any site a user visits can then use a service the "
     "user's browser reaches, on localhost too); a POST still needs a JSON Content-Type"},
    {"--jobs-db", "COLIMPACT_JOBS_DB", "FILE", SC_STRING, 0, 0, AT(jobs_db),
     "the --db file with -jobs before its .db",
     "the SQLite file of the long jobs (made when missing)"},
    {"--job-threads", "COLIMPACT_JOB_THREADS", "N", SC_INT, 1, 64, AT(job_threads), NULL,
     "workers running jobs (\"async\": true), at the lowest priority"},
    {"--max-jobs", "COLIMPACT_MAX_JOBS", "N", SC_INT, 1, 100000L, AT(max_jobs), NULL,
     "jobs queued or running at once; past it a job is answered 503 with Retry-After"},
    {"--jobs-keep", "COLIMPACT_JOBS_KEEP", "N", SC_LONG, 1, 100000000L, AT(jobs_keep), NULL,
     "finished jobs kept with their results; past it the oldest are removed"},
    {"--job-max-seconds", "COLIMPACT_JOB_MAX_SECONDS", "N", SC_INT, 0, (long)CI_MAX_SECONDS_MAX,
     AT(job_max_s), NULL,
     "work budget of one job (0 = none): refused at submission when its estimate is over (422 "
     "limit_exceeded)"},
};

#define N_OPTIONS (int)(sizeof options / sizeof options[0])

int sc_count(void)
{
    return N_OPTIONS;
}

const char *sc_flag(int i)
{
    return i >= 0 && i < N_OPTIONS ? options[i].flag : NULL;
}

const char *sc_env(int i)
{
    return i >= 0 && i < N_OPTIONS ? options[i].env : NULL;
}

/* A whole decimal number in [lo, hi]: 0, or -1. */
static int whole(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

/* Set option o of cfg from text s: 0, or -1 when s is no value of it. */
static int set(const sc_option *o, const char *s, http_config *cfg)
{
    char *field = (char *)cfg + o->at;
    long n = 0;
    switch (o->kind) {
    case SC_STRING:
        if (!*s)
            return -1;
        memcpy(field, &s, sizeof s);
        return 0;
    case SC_FORMAT: {
        int v = strcmp(s, "text") == 0 ? 0 : strcmp(s, "json") == 0 ? 1 : -1;
        if (v < 0)
            return -1;
        memcpy(field, &v, sizeof v);
        return 0;
    }
    case SC_ORIGINS:
        if (!hn_origin_list_ok(s) || cfg->n_cors_origin >= HTTP_CORS_MAX)
            return -1;
        cfg->cors_origin[cfg->n_cors_origin++] = s;
        return 0;
    case SC_MS: {
        char *end;
        errno = 0;
        double v = strtod(s, &end);
        if (errno || end == s || *end || !(v >= (double)o->lo && v <= (double)o->hi))
            return -1;
        memcpy(field, &v, sizeof v);
        return 0;
    }
    default:
        break;
    }
    if (whole(s, o->lo, o->hi, &n) < 0)
        return -1;
    if (o->kind == SC_INT) {
        int v = (int)n;
        memcpy(field, &v, sizeof v);
    } else if (o->kind == SC_LONG)
        memcpy(field, &n, sizeof n);
    else {
        long long v = (long long)n * 1024 * 1024;
        memcpy(field, &v, sizeof v);
    }
    return 0;
}

/* What values option o takes, for a message. */
static void range_text(const sc_option *o, char *buf, size_t cap)
{
    if (o->kind == SC_STRING)
        snprintf(buf, cap, "a non-empty %s", o->meta);
    else if (o->kind == SC_FORMAT)
        snprintf(buf, cap, "text or json");
    else if (o->kind == SC_ORIGINS)
        snprintf(buf, cap, "* or origins scheme://host[:port], comma-separated (%d times at most)",
                 HTTP_CORS_MAX);
    else if (o->kind == SC_MS)
        snprintf(buf, cap, "a number of ms in [%ld, %ld]", o->lo, o->hi);
    else
        snprintf(buf, cap, "a whole number in [%ld, %ld]%s", o->lo, o->hi,
                 o->kind == SC_MIB ? " (MiB)" : "");
}

static const sc_option *find(const char *flag)
{
    for (int i = 0; i < N_OPTIONS; i++)
        if (strcmp(options[i].flag, flag) == 0)
            return &options[i];
    return NULL;
}

static int from_environment(http_config *cfg, FILE *err)
{
    for (int i = 0; i < N_OPTIONS; i++) {
        const char *v = getenv(options[i].env);
        if (!v)
            continue;
        if (set(&options[i], v, cfg) < 0) {
            char r[96];
            range_text(&options[i], r, sizeof r);
            fprintf(err, "colimpact serve: %s=%s is not %s (%s)\n", options[i].env, v, r,
                    options[i].flag);
            return -1;
        }
    }
    return 0;
}

int sc_parse(http_config *cfg, int n, char **args, FILE *out, FILE *err)
{
    http_config_default(cfg);
    if (from_environment(cfg, err) < 0)
        return 2;
    int listed = 0; /* the first --cors-origin flag replaces the variable's list */
    for (int i = 0; i < n; i++) {
        if (strcmp(args[i], "--help") == 0 || strcmp(args[i], "-h") == 0) {
            sc_help(out);
            return 1;
        }
        const sc_option *o = find(args[i]);
        if (!o) {
            fprintf(err, "colimpact serve: unknown option %s (colimpact serve --help lists them)\n",
                    args[i]);
            return 2;
        }
        if (i + 1 >= n) {
            fprintf(err, "colimpact serve: %s needs a value (%s)\n", o->flag, o->meta);
            return 2;
        }
        if (o->kind == SC_ORIGINS && !listed++)
            cfg->n_cors_origin = 0;
        if (set(o, args[++i], cfg) < 0) {
            char r[96];
            range_text(o, r, sizeof r);
            fprintf(err, "colimpact serve: %s %s: the value must be %s\n", o->flag, args[i], r);
            return 2;
        }
    }
    return 0;
}

/* The default of option o, as text. */
static void default_text(const sc_option *o, const http_config *d, char *buf, size_t cap)
{
    const char *field = (const char *)d + o->at;
    if (o->dflt) {
        snprintf(buf, cap, "%s", o->dflt);
        return;
    }
    switch (o->kind) {
    case SC_STRING: {
        const char *s;
        memcpy(&s, field, sizeof s);
        snprintf(buf, cap, "%s", s ? s : "");
        break;
    }
    case SC_FORMAT:
    case SC_INT: {
        int v;
        memcpy(&v, field, sizeof v);
        if (o->kind == SC_FORMAT)
            snprintf(buf, cap, "%s", v ? "json" : "text");
        else
            snprintf(buf, cap, "%d", v);
        break;
    }
    case SC_LONG: {
        long v;
        memcpy(&v, field, sizeof v);
        snprintf(buf, cap, "%ld", v);
        break;
    }
    case SC_MIB: {
        long long v;
        memcpy(&v, field, sizeof v);
        snprintf(buf, cap, "%lld", v / (1024 * 1024));
        break;
    }
    case SC_MS: {
        double v;
        memcpy(&v, field, sizeof v);
        snprintf(buf, cap, "%g", v);
        break;
    }
    case SC_ORIGINS: /* its dflt says it */
        break;
    }
}

void sc_help(FILE *out)
{
    http_config d;
    http_config_default(&d);
    fputs("usage: colimpact serve [OPTION VALUE]...\n"
          "The HTTP service (README, The HTTP service; man colimpact).  Each option may also be\n"
          "set by its environment variable; a flag wins over the variable.\n\n",
          out);
    for (int i = 0; i < N_OPTIONS; i++) {
        const sc_option *o = &options[i];
        char def[64], r[96];
        default_text(o, &d, def, sizeof def);
        range_text(o, r, sizeof r);
        fprintf(out, "  %s %s\n      %s.\n      %s; default %s; env %s\n", o->flag, o->meta,
                o->help, r, def, o->env);
    }
    fputs("\nSIGINT or SIGTERM: in-flight requests finish, the cache's queue is committed.\n", out);
}
