/*
 * test_batch.c - batch solving: `colimpact batch` through the real binary
 * ($COLIMPACT_BIN) and hd_batch (POST /v1/batch's handler) in-process.
 * Every answer must be the single solve's, byte for byte but for the
 * measured cost.compute_ms, in order; a bad item gets the single solve's
 * error object plus its status (and line) while the others are answered;
 * exit codes, blank lines, the line, item and answer-size limits, the
 * cache.
 */
#include <criterion/criterion.h>

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "batch.h"
#include "cache.h"
#include "handler.h"
#include "test_proc.h"

#define PATH_LEN 4096

/* ---- helpers -------------------------------------------------------------- */

/* A growing string. */
typedef struct {
    char *p;
    size_t n, cap;
} sbuf;

static void sb_add(sbuf *b, const char *s, size_t len)
{
    if (b->n + len + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 1024;
        while (cap < b->n + len + 1)
            cap *= 2;
        b->p = realloc(b->p, cap);
        cr_assert_not_null(b->p);
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, len);
    b->n += len;
    b->p[b->n] = '\0';
}

static void sb_str(sbuf *b, const char *s)
{
    sb_add(b, s, strlen(s));
}

/* text with every "compute_ms":<number> value replaced by 0: the one field
   two computations of the same request may differ in.  malloc'd. */
static char *mask(const char *text)
{
    static const char key[] = "\"compute_ms\":";
    sbuf b = {NULL, 0, 0};
    const char *p = text, *k;
    while ((k = strstr(p, key)) != NULL) {
        const char *v = k + sizeof key - 1, *end = v;
        while (*end && strchr("0123456789+-.eE", *end))
            end++;
        cr_assert_gt(end, v, "compute_ms without a number");
        sb_add(&b, p, (size_t)(v - p));
        sb_str(&b, "0");
        p = end;
    }
    sb_str(&b, p);
    return b.p;
}

/* stdout of `colimpact solve` on text, without its newline; *status its
   exit code.  malloc'd. */
static char *cli_solve(const char *text, size_t len, int *status)
{
    static const char *const args[] = {"solve", NULL};
    tp_run_result r;
    *status = tp_run(args, text, len, &r);
    cr_assert(r.out_len > 0 && r.out[r.out_len - 1] == '\n', "solve printed no line: %s", r.err);
    r.out[r.out_len - 1] = '\0';
    char *out = r.out;
    r.out = NULL;
    tp_run_free(&r);
    return out;
}

/* The error line batch must print for text at line: the solve's error
   object with ,"status":S,"line":L added (line 0: without the line). */
static char *expected_error(const char *text, size_t len, int status, long line)
{
    int rc;
    char *e = cli_solve(text, len, &rc), tail[64];
    size_t n = strlen(e);
    cr_assert_eq(rc, hd_exit_code(status), "solve exit %d for status %d: %s", rc, status, e);
    cr_assert(n > 0 && e[n - 1] == '}' && strncmp(e, "{\"error\":", 9) == 0, "not an error: %s", e);
    if (line > 0)
        snprintf(tail, sizeof tail, ",\"status\":%d,\"line\":%ld}", status, line);
    else
        snprintf(tail, sizeof tail, ",\"status\":%d}", status);
    e[n - 1] = '\0';
    sbuf b = {NULL, 0, 0};
    sb_str(&b, e);
    sb_str(&b, tail);
    free(e);
    return b.p;
}

/* The lines of out (the newline of each replaced by NUL); returns the
   count, every line ending with a newline. */
static int split_lines(char *out, size_t len, char **lines, int max)
{
    int n = 0;
    char *p = out, *end = out + len;
    while (p < end) {
        char *nl = memchr(p, '\n', (size_t)(end - p));
        cr_assert_not_null(nl, "the last line has no newline");
        *nl = '\0';
        cr_assert_lt(n, max, "more than %d lines", max);
        lines[n++] = p;
        p = nl + 1;
    }
    return n;
}

static int run_batch(const char *in, size_t len, tp_run_result *r)
{
    static const char *const args[] = {"batch", NULL};
    return tp_run(args, in, len, r);
}

/* The shipped solve examples, each made one line. */
static int example_requests(char **req, int max)
{
    char dir[PATH_LEN];
    tp_path(dir, sizeof dir, "api/examples");
    DIR *d = opendir(dir);
    cr_assert_not_null(d, "cannot open %s", dir);
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d)) != NULL && n < max) {
        if (strncmp(e->d_name, "solve_", 6) != 0 || !strstr(e->d_name, ".json"))
            continue;
        char path[PATH_LEN + 256];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        char *t = tp_read_file(path, NULL);
        cr_assert_not_null(t, "cannot read %s", path);
        size_t l = strlen(t);
        while (l > 0 && (t[l - 1] == '\n' || t[l - 1] == '\r'))
            t[--l] = '\0';
        /* One line: a newline can only be whitespace between tokens. */
        for (char *c = t; *c; c++)
            if (*c == '\n' || *c == '\r')
                *c = ' ';
        req[n++] = t;
    }
    closedir(d);
    return n;
}

static const char good_a[] = "{\"model\":\"first_order\",\"params\":{\"m\":6,\"v\":1,\"e\":0.01},"
                             "\"options\":{\"history\":0}}";
static const char good_b[] = "{\"model\":\"linear\",\"params\":{\"m\":3,\"v\":1},\"options\":"
                             "{\"history\":10}}";
/* More steps than the request allows: 422 limit_exceeded. */
static const char refused[] =
    "{\"model\":\"first_order\",\"params\":{\"m\":6.5,\"v\":1,\"e\":0.01},"
    "\"options\":{\"history\":0,\"max_steps\":10}}";
static const char bad_json[] = "{\"params\":{\"m\":6,\"v\":1}";
static const char bad_field[] = "{\"params\":{\"m\":6,\"v\":1},\"modle\":\"linear\"}";
static const char bad_value[] = "{\"params\":{\"m\":-1,\"v\":1}}";

/* ---- the command line ----------------------------------------------------- */

/* Every shipped example and api/examples/batch.jsonl, in one batch: each
   line is `colimpact solve`'s answer, in order, byte for byte. */
Test(batch, cli_lines_equal_single_solves)
{
    char *req[64], path[PATH_LEN];
    int n = example_requests(req, 32);
    cr_assert_geq(n, 5, "only %d examples", n);
    tp_path(path, sizeof path, "api/examples/batch.jsonl");
    char *file = tp_read_file(path, NULL), *save = NULL;
    cr_assert_not_null(file, "cannot read %s", path);
    int from_file = 0;
    for (char *l = strtok_r(file, "\n", &save); l && n < 64; l = strtok_r(NULL, "\n", &save)) {
        req[n++] = strdup(l);
        from_file++;
    }
    free(file);
    cr_assert_geq(from_file, 5, "batch.jsonl has %d lines", from_file);

    sbuf in = {NULL, 0, 0};
    for (int i = 0; i < n; i++) {
        sb_str(&in, req[i]);
        sb_str(&in, "\n");
    }
    tp_run_result r;
    cr_assert_eq(run_batch(in.p, in.n, &r), 0, "batch exit %d: %s", r.status, r.err);
    char *lines[64];
    cr_assert_eq(split_lines(r.out, r.out_len, lines, 64), n, "not one line per request");
    for (int i = 0; i < n; i++) {
        int rc;
        char *single = cli_solve(req[i], strlen(req[i]), &rc);
        cr_assert_eq(rc, 0, "solve of line %d: %s", i + 1, single);
        char *a = mask(lines[i]), *b = mask(single);
        cr_expect_str_eq(a, b, "line %d differs from the single solve of %s", i + 1, req[i]);
        free(a);
        free(b);
        free(single);
        free(req[i]);
    }
    tp_run_free(&r);
    free(in.p);
}

/* Bad lines get their own error object, with the line number; the lines
   after them are answered; the exit code is the worst line's (2). */
Test(batch, cli_bad_lines_answered_and_batch_continues)
{
    /* A line one byte over HD_MAX_BODY (valid JSON padded with blanks). */
    size_t long_len = (size_t)HD_MAX_BODY + 1;
    char *longline = malloc(long_len + 1);
    cr_assert_not_null(longline);
    memset(longline, ' ', long_len);
    memcpy(longline, good_a, strlen(good_a));
    longline[long_len] = '\0';

    struct {
        const char *text;
        size_t len;
        int status; /* 200: answered */
    } item[] = {
        {good_a, strlen(good_a), 200},       {bad_json, strlen(bad_json), 400},
        {bad_field, strlen(bad_field), 400}, {refused, strlen(refused), 422},
        {longline, long_len, 413},           {bad_value, strlen(bad_value), 400},
        {good_b, strlen(good_b), 200},
    };
    const int n = (int)(sizeof item / sizeof item[0]);
    sbuf in = {NULL, 0, 0};
    for (int i = 0; i < n; i++) {
        sb_add(&in, item[i].text, item[i].len);
        sb_str(&in, "\n");
    }
    tp_run_result r;
    cr_expect_eq(run_batch(in.p, in.n, &r), 2, "exit %d, expected 2", r.status);
    char *lines[16];
    cr_assert_eq(split_lines(r.out, r.out_len, lines, 16), n, "not one line per request");
    for (int i = 0; i < n; i++) {
        char *want;
        if (item[i].status == 200) {
            int rc;
            want = cli_solve(item[i].text, item[i].len, &rc);
        } else {
            want = expected_error(item[i].text, item[i].len, item[i].status, i + 1);
        }
        char *a = mask(lines[i]), *b = mask(want);
        cr_expect_str_eq(a, b, "line %d", i + 1);
        free(a);
        free(b);
        free(want);
    }
    cr_expect(strstr(lines[4], "\"code\":\"too_large\"") != NULL, "over-long line: %.200s",
              lines[4]);
    tp_run_free(&r);
    free(in.p);
    free(longline);
}

/* 0 when every line succeeded; 1 when the worst was a failed computation;
   2 as soon as one line is a bad request, whichever comes first. */
Test(batch, cli_exit_code_is_the_worst_lines)
{
    struct {
        const char *const lines[4];
        int rc;
    } cases[] = {
        {{good_a, good_b, NULL}, 0},
        {{good_a, refused, good_b, NULL}, 1},
        {{refused, bad_value, good_a, NULL}, 2},
        {{bad_value, refused, NULL}, 2},
        {{NULL}, 0},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        sbuf in = {NULL, 0, 0};
        int n = 0;
        sb_str(&in, "");
        for (; cases[c].lines[n]; n++) {
            sb_str(&in, cases[c].lines[n]);
            sb_str(&in, "\n");
        }
        tp_run_result r;
        cr_expect_eq(run_batch(in.p, in.n, &r), cases[c].rc, "case %zu: exit %d, expected %d", c,
                     r.status, cases[c].rc);
        char *lines[8];
        cr_expect_eq(split_lines(r.out, r.out_len, lines, 8), n, "case %zu: line count", c);
        tp_run_free(&r);
        free(in.p);
    }
}

/* Blank lines (spaces, tabs, CR) are skipped but counted in the line
   numbers; a CRLF line and a last line without newline are answered. */
Test(batch, cli_blank_lines)
{
    sbuf in = {NULL, 0, 0};
    sb_str(&in, "\n  \t\n");   /* lines 1, 2: blank */
    sb_str(&in, good_a);       /* line 3 */
    sb_str(&in, "\r\n\r\n\n"); /* line 4, 5: blank */
    sb_str(&in, bad_value);    /* line 6 */
    sb_str(&in, "\n");
    sb_str(&in, good_b); /* line 7, no newline */
    tp_run_result r;
    cr_expect_eq(run_batch(in.p, in.n, &r), 2, "exit %d", r.status);
    char *lines[8];
    cr_assert_eq(split_lines(r.out, r.out_len, lines, 8), 3, "3 answers expected");
    int rc;
    char *s3 = cli_solve(good_a, strlen(good_a), &rc), *s7 = cli_solve(good_b, strlen(good_b), &rc);
    char *e6 = expected_error(bad_value, strlen(bad_value), 400, 6);
    char *a = mask(lines[0]), *b = mask(s3);
    cr_expect_str_eq(a, b, "line 3 (CRLF)");
    free(a);
    free(b);
    cr_expect_str_eq(lines[1], e6, "line 6");
    a = mask(lines[2]);
    b = mask(s7);
    cr_expect_str_eq(a, b, "line 7 (no newline)");
    free(a);
    free(b);
    free(s3);
    free(s7);
    free(e6);
    tp_run_free(&r);
    free(in.p);

    /* Only blanks: nothing to answer, success. */
    cr_expect_eq(run_batch("\n \n\r\n", 5, &r), 0);
    cr_expect_eq(r.out_len, 0u, "output for blank input: %s", r.out);
    tp_run_free(&r);
}

/* At most HD_BATCH_MAX_LINES request lines: the next one is answered with
   a too_large error naming "line" and reading stops (exit 2). */
Test(batch, cli_line_limit)
{
    const long n = HD_BATCH_MAX_LINES + 2;
    sbuf in = {NULL, 0, 0};
    for (long i = 0; i < n; i++)
        sb_str(&in, "{}\n"); /* cheap: a 400 without a solve */
    tp_run_result r;
    cr_expect_eq(run_batch(in.p, in.n, &r), 2, "exit %d", r.status);
    long count = 0;
    const char *last = r.out;
    for (size_t i = 0; i < r.out_len; i++)
        if (r.out[i] == '\n') {
            count++;
            if (i + 1 < r.out_len)
                last = r.out + i + 1;
        }
    cr_expect_eq(count, HD_BATCH_MAX_LINES + 1, "%ld lines out", count);
    char want[64];
    snprintf(want, sizeof want, "\"status\":413,\"line\":%ld}\n", HD_BATCH_MAX_LINES + 1);
    cr_expect(strstr(last, "\"code\":\"too_large\"") && strstr(last, "\"field\":\"line\"") &&
                  strstr(last, want),
              "last line: %s", last);
    cr_expect(strstr(r.out, "\"line\":100000}") != NULL, "line 100000 is answered");
    tp_run_free(&r);
    free(in.p);
}

/* The stream function itself (what the command line runs), with a small
   limit: blank lines do not count; a missing file is an io_error. */
Test(batch, stream_limit_in_process)
{
    static const char in[] = "{}\n\n{\"params\":{}}\n  \n[]\n{}\n{}\n";
    FILE *fi = fmemopen((void *)in, sizeof in - 1, "r");
    char *obuf = NULL;
    size_t olen = 0;
    FILE *fo = open_memstream(&obuf, &olen);
    cr_assert(fi && fo);
    int rc = hd_batch_stream(fi, fo, 3);
    fclose(fi);
    fclose(fo);
    cr_expect_eq(rc, 2);
    char *lines[8];
    cr_assert_eq(split_lines(obuf, olen, lines, 8), 4, "%s", obuf);
    cr_expect(strstr(lines[0], "\"line\":1}") && strstr(lines[1], "\"line\":3}") &&
              strstr(lines[2], "\"line\":5}"));
    cr_expect(strstr(lines[3], "\"field\":\"line\"") && strstr(lines[3], "\"line\":6}"), "%s",
              lines[3]);
    free(obuf);

    static const char *const args[] = {"batch", "/nonexistent/batch.jsonl", NULL};
    tp_run_result r;
    cr_expect_eq(tp_run(args, NULL, 0, &r), 2);
    cr_expect(strstr(r.out, "\"code\":\"io_error\"") != NULL, "%s", r.out);
    tp_run_free(&r);
}

/* ---- POST /v1/batch (hd_batch) -------------------------------------------- */

/* hd_solve's answer for one item as a batch item: the body, or the error
   with ,"status":S.  malloc'd. */
static char *single_item(const char *text)
{
    hd_reply r;
    hd_solve(text, strlen(text), &r);
    cr_assert_not_null(r.body);
    if (r.http_status == 200)
        return r.body;
    size_t n = strlen(r.body);
    char tail[32];
    snprintf(tail, sizeof tail, ",\"status\":%d}", r.http_status);
    r.body[n - 1] = '\0';
    sbuf b = {NULL, 0, 0};
    sb_str(&b, r.body);
    sb_str(&b, tail);
    free(r.body);
    return b.p;
}

static char *batch_body(const char *const *items, int n)
{
    sbuf b = {NULL, 0, 0};
    sb_str(&b, "{\"requests\": [");
    for (int i = 0; i < n; i++) {
        sb_str(&b, i ? ",\n  " : "");
        sb_str(&b, items[i]);
    }
    sb_str(&b, "]}");
    return b.p;
}

static char *expected_results(const char *const *items, int n)
{
    sbuf b = {NULL, 0, 0};
    sb_str(&b, "{\"results\":[");
    for (int i = 0; i < n; i++) {
        char *s = single_item(items[i]);
        sb_str(&b, i ? "," : "");
        sb_str(&b, s);
        free(s);
    }
    sb_str(&b, "]}");
    return b.p;
}

/* Good and bad items, some spelled oddly (blanks, escapes, brackets in
   strings): the answer is the single solves' answers, in order, byte for
   byte; the batch is 200 even though items failed. */
Test(batch, http_items_equal_single_solves)
{
    const char *const items[] = {
        good_a,    "{ \"params\" : { \"m\" : 6e0 , \"v\" : 1.0 } , \"model\" : \"linear\" }",
        refused,   bad_field,
        bad_value, "{\"params\":{\"m\":6,\"v\":1},\"x]}\\\"[{\":[1,{\"a\":\"]\"}]}",
        "[1, 2]",  "\"a string\"",
        good_b,
    };
    const int n = (int)(sizeof items / sizeof items[0]);
    char *body = batch_body(items, n), *want = expected_results(items, n);
    hd_reply r;
    int hits = -1, misses = -1;
    hd_batch(body, strlen(body), NULL, &r, &hits, &misses);
    cr_assert_eq(r.http_status, 200, "%s", r.body);
    char *a = mask(r.body), *b = mask(want);
    cr_expect_str_eq(a, b);
    cr_expect_eq(hits, 0);
    cr_expect_eq(misses, 0);
    free(a);
    free(b);
    free(r.body);
    free(body);
    free(want);

    /* Every shipped example in one batch. */
    char *req[32];
    int m = example_requests(req, 32);
    body = batch_body((const char *const *)req, m);
    want = expected_results((const char *const *)req, m);
    hd_batch(body, strlen(body), NULL, &r, NULL, NULL);
    cr_assert_eq(r.http_status, 200);
    a = mask(r.body);
    b = mask(want);
    cr_expect_str_eq(a, b, "the examples in a batch differ from single solves");
    free(a);
    free(b);
    free(r.body);
    free(body);
    free(want);
    for (int i = 0; i < m; i++)
        free(req[i]);
}

static void expect_refused(const char *body, size_t len, int status, const char *field)
{
    hd_reply r;
    hd_batch(body, len, NULL, &r, NULL, NULL);
    cr_expect_eq(r.http_status, status, "%.80s: status %d", body, r.http_status);
    cJSON *o = cJSON_Parse(r.body);
    const cJSON *e = tp_get(o, "error"), *f = tp_get(e, "field");
    cr_expect(cJSON_IsString(f) && strcmp(f->valuestring, field) == 0, "%.80s: %s", body, r.body);
    cJSON_Delete(o);
    free(r.body);
}

/* A malformed body is refused as a whole, naming the field. */
Test(batch, http_body_shape)
{
    expect_refused("[{\"params\":{\"m\":6,\"v\":1}}]", 26, 400, "requests");
    expect_refused("{\"requests\":{}}", 15, 400, "requests");
    expect_refused("{}", 2, 400, "requests");
    expect_refused("{\"requests\":[],\"x\":1}", 21, 400, "x");
    expect_refused("{\"requests\":[],\"requests\":[]}", 29, 400, "requests");
    expect_refused("{\"requests\":[", 13, 400, "body");
    expect_refused("42", 2, 400, "body");

    /* HD_BATCH_MAX_ITEMS items are answered, one more is refused. */
    for (int extra = 0; extra <= 1; extra++) {
        int n = HD_BATCH_MAX_ITEMS + extra;
        sbuf b = {NULL, 0, 0};
        sb_str(&b, "{\"requests\":[");
        for (int i = 0; i < n; i++)
            sb_str(&b, i ? ",{}" : "{}");
        sb_str(&b, "]}");
        if (extra) {
            expect_refused(b.p, b.n, 400, "requests");
        } else {
            hd_reply r;
            hd_batch(b.p, b.n, NULL, &r, NULL, NULL);
            cr_expect_eq(r.http_status, 200);
            cJSON *o = cJSON_Parse(r.body);
            cr_expect_eq(cJSON_GetArraySize(tp_get(o, "results")), n);
            cJSON_Delete(o);
            free(r.body);
        }
        free(b.p);
    }

    /* An empty batch answers an empty list; over HD_MAX_BODY is a 413. */
    hd_reply r;
    hd_batch("{\"requests\":[]}", 15, NULL, &r, NULL, NULL);
    cr_expect_eq(r.http_status, 200);
    cr_expect_str_eq(r.body, "{\"results\":[]}");
    free(r.body);
    hd_batch("{}", (size_t)HD_MAX_BODY + 1, NULL, &r, NULL, NULL);
    cr_expect_eq(r.http_status, 413);
    free(r.body);
}

/* Past the answer-size bound the remaining items are not computed: each
   gets a 413 too_large item; the items before are whole. */
Test(batch, http_answer_size_bound)
{
    const char *const items[] = {good_b, good_a, good_b};
    char *body = batch_body(items, 3), *first = single_item(good_b);
    size_t bound = strlen("{\"results\":[") + strlen(first) + 2 + 10;
    hd_reply r;
    hd_batch_limited(body, strlen(body), NULL, bound, &r, NULL, NULL);
    cr_assert_eq(r.http_status, 200);
    cJSON *o = cJSON_Parse(r.body);
    const cJSON *res = tp_get(o, "results");
    cr_assert_eq(cJSON_GetArraySize(res), 3);
    cr_expect(cJSON_IsNumber(tp_get(cJSON_GetArrayItem(res, 0), "cr")), "item 0 solved");
    for (int i = 1; i < 3; i++) {
        const cJSON *it = cJSON_GetArrayItem(res, i);
        cr_expect_eq(tp_get(it, "status")->valueint, 413, "item %d", i);
        cr_expect_str_eq(tp_get(tp_get(it, "error"), "code")->valuestring, "too_large");
    }
    char *a = mask(r.body), *b = mask(first);
    cr_expect(strncmp(a + strlen("{\"results\":["), b, strlen(b)) == 0, "item 0 is not whole");
    free(a);
    free(b);
    cJSON_Delete(o);
    free(r.body);
    free(body);
    free(first);
}

/* Items go through the result cache like single solves: a repeated batch
   is answered from it item by item, "cached":true, the bodies otherwise
   the same; failed items are not cached. */
Test(batch, http_items_use_the_cache)
{
    char dir[] = "/tmp/colimpact-batch-XXXXXX", path[256], warn[512];
    cr_assert_not_null(mkdtemp(dir), "mkdtemp: %s", strerror(errno));
    snprintf(path, sizeof path, "%s/cache.db", dir);
    int rebuilt = 0;
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
    cache_db *db = cache_open(path, 1000);
    cr_assert_not_null(db);

    const char *const items[] = {good_a, bad_value, good_b, refused};
    char *body = batch_body(items, 4);
    hd_reply r1, r2;
    int hits = -1, misses = -1;
    hd_batch(body, strlen(body), db, &r1, &hits, &misses);
    cr_assert_eq(r1.http_status, 200);
    cr_expect_eq(hits, 0);
    cr_expect_eq(misses, 2);
    hd_batch(body, strlen(body), db, &r2, &hits, &misses);
    cr_assert_eq(r2.http_status, 200);
    cr_expect_eq(hits, 2);
    cr_expect_eq(misses, 0);

    cJSON *o1 = cJSON_Parse(r1.body), *o2 = cJSON_Parse(r2.body);
    for (int i = 0; i < 4; i++) {
        const cJSON *a = cJSON_GetArrayItem(tp_get(o1, "results"), i);
        const cJSON *b = cJSON_GetArrayItem(tp_get(o2, "results"), i);
        int solved = i == 0 || i == 2;
        if (solved) {
            cr_expect(cJSON_IsFalse(tp_get(a, "cached")), "item %d first", i);
            cr_expect(cJSON_IsTrue(tp_get(b, "cached")), "item %d repeated", i);
        } else {
            cr_expect(tp_get(b, "cached") == NULL && tp_get(b, "error"), "item %d", i);
        }
    }
    /* Byte for byte: the second answer is the first with the flags set. */
    char *flipped = strdup(r1.body);
    for (char *p; (p = strstr(flipped, "\"cached\":false")) != NULL;) {
        memmove(p + 9, p + 10, strlen(p + 10) + 1); /* "false" -> "true" */
        memcpy(p + 9, "true", 4);
    }
    cr_expect_str_eq(r2.body, flipped);
    free(flipped);
    cJSON_Delete(o1);
    cJSON_Delete(o2);
    free(r1.body);
    free(r2.body);
    free(body);
    cache_close(db);
    char f[300];
    static const char *const sfx[] = {"", "-wal", "-shm"};
    for (int i = 0; i < 3; i++) {
        snprintf(f, sizeof f, "%s%s", path, sfx[i]);
        unlink(f);
    }
    rmdir(dir);
}
