/*
 * main.c - the colimpact command line.
 *
 *   colimpact solve   [FILE|-]   solve request (stdin without FILE or with -)
 *   colimpact batch   [FILE|-]   JSON lines of solve requests (batch.h)
 *   colimpact sweep   [FILE|-]   sweep request (sweep_handler.h)
 *   colimpact regions [FILE|-]   region map request (regions_handler.h)
 *   colimpact boundary [FILE|-]  boundary points on a line (boundary_handler.h)
 *   colimpact design   [FILE|-]  allowable speed or mass in SI (design_handler.h)
 *   colimpact serve   [flags]    the HTTP server (http.h)
 *   colimpact --version
 *
 * The response goes to stdout with a trailing newline; exit 0 on success,
 * 2 for a bad request (the same error object as HTTP 400/413), 1 when the
 * computation failed.
 */
#include "analysis.h"
#include "batch.h"
#include "handler.h"
#include "http.h"

#include <gsl/gsl_errno.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
    "usage: colimpact solve   [FILE|-]   solve request (JSON) -> solve response\n"
    "       colimpact batch   [FILE|-]   JSON lines of solve requests -> one answer line each\n"
    "                                    (at most 100000 request lines)\n"
    "       colimpact regions [FILE|-]   regions request -> interaction curves (JSON or SVG)\n"
    "       colimpact sweep   [FILE|-]   sweep request (JSON) -> C_R and peak loads along m or v\n"
    "       colimpact boundary [FILE|-]  boundary request -> the boundary points on a line\n"
    "       colimpact design   [FILE|-]  design request -> allowable impact speed or mass (SI)\n"
    "       colimpact serve   [--bind 127.0.0.1] [--port 8080] [--db colimpact.db]\n"
    "                         [--threads N] [--max-inflight N] [--cache-rows N]\n"
    "                         [--cache-mb N] [--cache-queue N] [--max-request-seconds N]\n"
    "                         [--long-threads N] [--long-queue N] [--short-lane-ms X]\n"
    "                         [--max-connections N] [--max-connections-per-ip N]\n"
    "                         [--request-read-seconds N] [--idle-answer-seconds N]\n"
    "                         [--log-format text|json]\n"
    "         --max-request-seconds N  work budget of one request (default 30; 0 = none):\n"
    "                          refused before any work when its estimate is over\n"
    "                          (422 limit_exceeded), stopped at the deadline (503\n"
    "                          deadline_exceeded); a client that leaves stops its work\n"
    "         --short-lane-ms X  work estimated above X ms (default 20) runs in the long\n"
    "                          lane, so that it never holds a thread that cheap requests\n"
    "                          (health, cache hits, small solves) need\n"
    "         --long-threads N --long-queue N  the long lane's workers (default: --threads)\n"
    "                          and waiting places (default 16); when both are taken a\n"
    "                          long request is answered 503 with Retry-After at once\n"
    "         --max-connections N  open at once (default 8192, or what the open-file\n"
    "                          limit allows); --max-connections-per-ip N (default 128)\n"
    "         --request-read-seconds N  a request's headers and body must arrive within\n"
    "                          N s of the connection's start or of its previous answer\n"
    "                          (default 10; 0 = no limit); then the connection is closed\n"
    "         --idle-answer-seconds N  an answer the client does not read for N s is\n"
    "                          dropped with its connection (default 30)\n"
    "         --cache-rows N   rows kept in the cache (default 100000)\n"
    "         --cache-mb N     MiB of keys and compressed bodies kept (default 512)\n"
    "         --cache-queue N  answers waiting to be written, at most (default 1024;\n"
    "                          more are served but not cached)\n"
    "         past --cache-rows or --cache-mb the oldest rows are evicted\n"
    "         --log-format F   the request log on stderr, one line per answer: text\n"
    "                          (default) or json (one object a line)\n"
    "       colimpact --version\n"
    "       colimpact --warning-codes   the names of warning_codes, one a line\n"
    "Exit status: 0 ok, 2 bad request, 1 computation failed.\n";

/* Print the reply body and return the exit code for its status. */
static int emit(const hd_reply *r)
{
    static const char oom[] =
        "{\"error\":{\"code\":\"out_of_memory\",\"message\":\"out of memory\",\"field\":null}}";
    const char *body = r->body ? r->body : oom;
    if (fputs(body, stdout) == EOF || fputc('\n', stdout) == EOF || fflush(stdout) != 0) {
        fprintf(stderr, "colimpact: cannot write the response: %s\n", strerror(errno));
        return 1;
    }
    return hd_exit_code(r->body ? r->http_status : 500);
}

/* Read at most HD_MAX_BODY + 1 bytes of path ("-" = stdin): enough for the
   handler to refuse a larger body with its 413 reply.  Returns 0, or -1
   with *err filled. */
static int read_request(const char *path, char **buf, size_t *len, hd_reply *err)
{
    int is_stdin = strcmp(path, "-") == 0;
    FILE *f = is_stdin ? stdin : fopen(path, "rb");
    size_t cap = HD_MAX_BODY + 1, n = 0;
    char *b;

    if (!f) {
        hd_reply_error(err, 400, "io_error", "file", "cannot open %s: %s", path, strerror(errno));
        return -1;
    }
    b = malloc(cap);
    if (!b) {
        if (!is_stdin)
            fclose(f);
        hd_reply_error(err, 500, "out_of_memory", NULL, "cannot allocate the input buffer");
        return -1;
    }
    while (n < cap) {
        size_t got = fread(b + n, 1, cap - n, f);
        if (got == 0)
            break;
        n += got;
    }
    if (ferror(f)) {
        int e = errno;
        free(b);
        if (!is_stdin)
            fclose(f);
        hd_reply_error(err, 400, "io_error", "file", "cannot read %s: %s",
                       is_stdin ? "stdin" : path, strerror(e));
        return -1;
    }
    if (!is_stdin)
        fclose(f);
    *buf = b;
    *len = n;
    return 0;
}

enum { CMD_SOLVE, CMD_SWEEP, CMD_REGIONS, CMD_BOUNDARY, CMD_DESIGN };

/* Read the request (file or stdin), run its handler, print the answer. */
static int cmd_request(int argc, char **argv, int which)
{
    hd_reply reply = {0, NULL, NULL};
    char *buf = NULL;
    size_t len = 0;
    int rc;

    if (argc > 3) {
        fputs(usage_text, stderr);
        return 2;
    }
    if (read_request(argc == 3 ? argv[2] : "-", &buf, &len, &reply) == 0) {
        int svg = 0;
        if (which == CMD_SWEEP)
            hd_sweep(buf, len, hd_threads(), &reply);
        else if (which == CMD_REGIONS)
            hd_regions(buf, len, hd_threads(), NULL, &reply, NULL, &svg);
        else if (which == CMD_BOUNDARY)
            hd_boundary(buf, len, hd_threads(), NULL, &reply, NULL);
        else if (which == CMD_DESIGN)
            hd_design(buf, len, hd_threads(), NULL, &reply, NULL);
        else
            hd_solve(buf, len, &reply);
        free(buf);
    }
    rc = emit(&reply);
    free(reply.body);
    return rc;
}

/* JSON lines from the file (or stdin), answered line by line. */
static int cmd_batch(int argc, char **argv)
{
    const char *path = argc == 3 ? argv[2] : "-";
    int is_stdin = strcmp(path, "-") == 0, rc;
    FILE *f;

    if (argc > 3) {
        fputs(usage_text, stderr);
        return 2;
    }
    f = is_stdin ? stdin : fopen(path, "rb");
    if (!f) {
        hd_reply err;
        hd_reply_error(&err, 400, "io_error", "file", "cannot open %s: %s", path, strerror(errno));
        rc = emit(&err);
        free(err.body);
        return rc;
    }
    rc = hd_batch_stream(f, stdout, HD_BATCH_MAX_LINES);
    if (!is_stdin)
        fclose(f);
    return rc;
}

/* A whole decimal number in [lo, hi], or -1. */
static long parse_count(const char *s, long lo, long hi)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return -1;
    return v;
}

/* A number of milliseconds in [0, 1e7] (--short-lane-ms): 0, or -1. */
static int parse_ms(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !(v >= 0.0 && v <= 1e7))
        return -1;
    *out = v;
    return 0;
}

/* --log-format: 0 text, 1 json, -1 neither. */
static int parse_log_format(const char *s)
{
    return strcmp(s, "text") == 0 ? 0 : strcmp(s, "json") == 0 ? 1 : -1;
}

/* The options of connections and the log: 1 when opt is one of them and
   val valid (cfg set), else 0. */
static int connection_option(http_config *cfg, const char *opt, const char *val)
{
    long n = 0;
    if (strcmp(opt, "--max-connections") == 0 && (n = parse_count(val, 1, 1000000L)) >= 0)
        cfg->max_connections = (int)n;
    else if (strcmp(opt, "--max-connections-per-ip") == 0 &&
             (n = parse_count(val, 0, 1000000L)) >= 0)
        cfg->max_connections_per_ip = (int)n;
    else if (strcmp(opt, "--request-read-seconds") == 0 && (n = parse_count(val, 0, 3600)) >= 0)
        cfg->request_read_s = (int)n;
    else if (strcmp(opt, "--idle-answer-seconds") == 0 && (n = parse_count(val, 1, 3600)) >= 0)
        cfg->conn_timeout_s = (int)n;
    else if (strcmp(opt, "--log-format") == 0 && (n = parse_log_format(val)) >= 0)
        cfg->log_json = (int)n;
    else
        return 0;
    return 1;
}

static int cmd_serve(int argc, char **argv)
{
    http_config cfg;
    http_config_default(&cfg);
    for (int i = 2; i < argc; i++) {
        const char *opt = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        long n = 0;
        if (strcmp(opt, "--help") == 0) {
            fputs(usage_text, stdout);
            return 0;
        }
        if (!val) {
            fprintf(stderr, "colimpact serve: %s needs a value\n", opt);
            return 2;
        }
        i++;
        if (strcmp(opt, "--bind") == 0)
            cfg.bind = val;
        else if (strcmp(opt, "--db") == 0)
            cfg.db = val;
        else if (strcmp(opt, "--port") == 0 && (n = parse_count(val, 0, 65535)) >= 0)
            cfg.port = (int)n;
        else if (strcmp(opt, "--threads") == 0 && (n = parse_count(val, 1, 64)) >= 0)
            cfg.threads = (int)n;
        else if (strcmp(opt, "--max-inflight") == 0 && (n = parse_count(val, 1, 4096)) >= 0)
            cfg.max_inflight = (int)n;
        else if (strcmp(opt, "--cache-rows") == 0 && (n = parse_count(val, 1, 100000000L)) >= 0)
            cfg.cache_rows = n;
        else if (strcmp(opt, "--cache-mb") == 0 &&
                 (n = parse_count(val, 1, 16L * 1024 * 1024)) >= 0)
            cfg.cache_bytes = (long long)n * 1024 * 1024;
        else if (strcmp(opt, "--max-request-seconds") == 0 &&
                 (n = parse_count(val, 0, (long)CI_MAX_SECONDS_MAX)) >= 0)
            cfg.max_request_s = (int)n;
        else if (strcmp(opt, "--cache-queue") == 0 && (n = parse_count(val, 1, 1000000L)) >= 0)
            cfg.cache_queue = (int)n;
        else if (strcmp(opt, "--long-threads") == 0 && (n = parse_count(val, 1, 64)) >= 0)
            cfg.long_threads = (int)n;
        else if (strcmp(opt, "--long-queue") == 0 && (n = parse_count(val, 0, 4096)) >= 0)
            cfg.long_queue = (int)n;
        else if (strcmp(opt, "--short-lane-ms") == 0 && parse_ms(val, &cfg.short_lane_ms) == 0)
            ;
        else if (connection_option(&cfg, opt, val))
            ;
        else {
            fprintf(stderr, "colimpact serve: bad option or value: %s %s\n", opt, val);
            fputs(usage_text, stderr);
            return 2;
        }
    }
    return http_serve(&cfg);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off(); /* GSL reports errors to the core instead of aborting */
    if (argc < 2) {
        fputs(usage_text, stderr);
        return 2;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("colimpact %s (models %s, %s, %s)\n", CI_VERSION, CI_MODEL_VERSION_LINEAR,
               CI_MODEL_VERSION_FO, CI_MODEL_VERSION_FE);
        return fflush(stdout) == 0 ? 0 : 1;
    }
    if (strcmp(argv[1], "--warning-codes") == 0) {
        for (int c = 0; c < CI_WARN_COUNT; c++)
            printf("%s\n", ci_warning_name((ci_warning_code)c));
        return fflush(stdout) == 0 ? 0 : 1;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs(usage_text, stdout);
        return 0;
    }
    if (strcmp(argv[1], "solve") == 0)
        return cmd_request(argc, argv, CMD_SOLVE);
    if (strcmp(argv[1], "batch") == 0)
        return cmd_batch(argc, argv);
    if (strcmp(argv[1], "sweep") == 0)
        return cmd_request(argc, argv, CMD_SWEEP);
    if (strcmp(argv[1], "regions") == 0)
        return cmd_request(argc, argv, CMD_REGIONS);
    if (strcmp(argv[1], "boundary") == 0)
        return cmd_request(argc, argv, CMD_BOUNDARY);
    if (strcmp(argv[1], "design") == 0)
        return cmd_request(argc, argv, CMD_DESIGN);
    if (strcmp(argv[1], "serve") == 0)
        return cmd_serve(argc, argv);
    fprintf(stderr, "colimpact: unknown command '%s'\n", argv[1]);
    fputs(usage_text, stderr);
    return 2;
}
