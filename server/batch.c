/*
 * batch.c - many solve requests in one call: the JSON-lines stream of
 * `colimpact batch` and the body of POST /v1/batch, both answered item by
 * item by hd_batch_item (= the single solve).  See batch.h.
 */
#include "batch.h"

#include "strbuf.h"

#include "fields.h"
#include "jsonutil.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The error item when even the error text could not be allocated. */
static const char oom_item[] =
    "{\"error\":{\"code\":\"out_of_memory\",\"message\":\"out of memory\",\"field\":null},"
    "\"status\":500}";

/* out->body {"error":{...}} becomes {"error":{...},"status":S[,"line":L]}.
   Out of memory: body NULL, status 500. */
static void add_status(hd_reply *out, long line)
{
    char tail[64];
    size_t n;
    char *b;

    if (!out->body) {
        out->http_status = 500;
        return;
    }
    n = strlen(out->body);
    if (line > 0)
        snprintf(tail, sizeof tail, ",\"status\":%d,\"line\":%ld}", out->http_status, line);
    else
        snprintf(tail, sizeof tail, ",\"status\":%d}", out->http_status);
    /* The handler's error objects are cJSON output: they end with '}'. */
    if (n == 0 || out->body[n - 1] != '}' || !(b = malloc(n + strlen(tail)))) {
        free(out->body);
        out->body = NULL;
        out->http_status = 500;
        return;
    }
    memcpy(b, out->body, n - 1);
    strcpy(b + n - 1, tail);
    free(out->body);
    out->body = b;
}

void hd_batch_item(const char *json, size_t len, struct cache_db *db, long line, hd_reply *out,
                   hd_cache_state *state)
{
    hd_solve_as(json, len, db, HD_ACCEPT_JSON_ONLY, out, state);
    if (out->http_status != 200 || !out->body)
        add_status(out, line);
}

/* ---- the command line: JSON lines ----------------------------------------- */

static int is_blank(const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (s[i] != ' ' && s[i] != '\t' && s[i] != '\r')
            return 0;
    return 1;
}

/* Bytes of in already read into its buffer: a next line that needs no
   wait.  glibc only (the fields gnulib's freadahead reads); elsewhere 0,
   which flushes after every line. */
static size_t input_ahead(FILE *in)
{
#if defined(__GLIBC__)
    return in && in->_IO_read_ptr < in->_IO_read_end ? (size_t)(in->_IO_read_end - in->_IO_read_ptr)
                                                     : 0;
#else
    (void)in;
    return 0;
#endif
}

/* One answer line, flushed when the next request line is not already
   buffered: a tool that sends a line and waits gets its answer at once,
   while a file of lines is answered in large writes, not one per line.
   0, or -1 if out failed. */
static int put_line(FILE *out, FILE *in, const char *body)
{
    if (fputs(body, out) == EOF || fputc('\n', out) == EOF ||
        (input_ahead(in) == 0 && fflush(out) != 0)) {
        fprintf(stderr, "colimpact: cannot write the answer: %s\n", strerror(errno));
        return -1;
    }
    return 0;
}

/* An error line made here (not by the solve), with its exit code. */
static int put_error(FILE *out, long line, int status, const char *code, const char *field,
                     const char *msg)
{
    hd_reply r;
    hd_reply_error(&r, status, code, field, "%s", msg);
    add_status(&r, line);
    int exit_code = hd_exit_code(r.body ? r.http_status : 500);
    int rc = put_line(out, NULL, r.body ? r.body : oom_item);
    free(r.body);
    return rc < 0 ? -1 : exit_code;
}

int hd_batch_stream(FILE *in, FILE *out, long max_lines)
{
    /* One line and one byte more: a longer line is known to be too long
       (the handler answers len > HD_MAX_BODY with its 413 before reading). */
    const size_t keep = (size_t)HD_MAX_BODY + 1;
    char *buf = malloc(keep);
    long line = 0, requests = 0;
    int worst = 0, rc;

    if (!buf) {
        put_error(out, 0, 500, "out_of_memory", NULL, "cannot allocate the line buffer");
        return 1;
    }
    for (;;) {
        size_t n = 0;
        int c, any = 0;
        while ((c = getc_unlocked(in)) != EOF && c != '\n') {
            any = 1;
            if (n < keep)
                buf[n++] = (char)c;
        }
        if (c == EOF && ferror(in)) {
            char msg[256];
            snprintf(msg, sizeof msg, "cannot read line %ld: %s", line + 1, strerror(errno));
            rc = put_error(out, line + 1, 400, "io_error", "file", msg);
            worst = rc < 0 ? 1 : 2;
            break;
        }
        if (c == EOF && !any)
            break;
        line++;
        if (n <= HD_MAX_BODY && is_blank(buf, n)) {
            if (c == EOF)
                break;
            continue;
        }
        if (++requests > max_lines) {
            char msg[256];
            snprintf(msg, sizeof msg,
                     "more than %ld request lines in one batch; line %ld and the rest are not "
                     "read",
                     max_lines, line);
            rc = put_error(out, line, 413, "too_large", "line", msg);
            worst = rc < 0 ? 1 : 2;
            break;
        }
        hd_reply r;
        hd_batch_item(buf, n, NULL, line, &r, NULL);
        if (put_line(out, in, r.body ? r.body : oom_item) < 0) {
            free(r.body);
            free(buf);
            return 1;
        }
        rc = hd_exit_code(r.body ? r.http_status : 500);
        free(r.body);
        if (rc > worst)
            worst = rc; /* 2 (bad request) over 1 (computation failed) over 0 */
        if (c == EOF)
            break;
    }
    free(buf);
    if (fflush(out) != 0) {
        fprintf(stderr, "colimpact: cannot write the answer: %s\n", strerror(errno));
        return 1;
    }
    return worst;
}

/* ---- HTTP: {"requests": [...]} --------------------------------------------- */

/* The request texts are taken from the body as sent, byte for byte, so that
   every item gets exactly the single solve's answer (and error message).
   The body has passed the strict syntax check, whose scanner (jsonutil.h)
   finds where each value ends. */

/* Offset of the value of the k-th member of the top-level object. */
static size_t member_value(const char *s, size_t n, int k)
{
    size_t i = ju_skip_ws(s, n, 0) + 1; /* '{' */
    for (int m = 0; i < n; m++) {
        i = ju_value_end(s, n, ju_skip_ws(s, n, i));   /* the key */
        i = ju_skip_ws(s, n, ju_skip_ws(s, n, i) + 1); /* ':' */
        if (m == k)
            return i;
        i = ju_skip_ws(s, n, ju_value_end(s, n, i)) + 1; /* ',' */
    }
    return n;
}

static const char *const batch_keys[] = {"requests", "async", NULL};

/* Validate the body; 0 with the number of items and the index of the
   "requests" member, or -1 with out set. */
static int parse_batch(const char *json, size_t len, int *count, int *member, hd_reply *out)
{
    cJSON *root, *c;
    int rc = -1, k = 0;

    if (hd_parse_json(json, len, &root, out) < 0)
        return -1;
    if (cJSON_IsArray(root)) {
        fd_bad(out, "invalid_type", "requests",
               "the body must be an object {\"requests\": [...]}, not a bare array");
        goto done;
    }
    if (!cJSON_IsObject(root)) {
        fd_bad(out, "invalid_type", "body",
               "the body must be an object {\"requests\": [...]}, not %s", fd_type_name(root));
        goto done;
    }
    int async = 0; /* the transport's (a job); checked here, not used */
    if (fd_check_keys(root, "", batch_keys, out) < 0 ||
        fd_get_bool(root, "", "async", &async, out) < 0)
        goto done;
    for (c = root->child; c && strcmp(c->string, "requests") != 0; c = c->next)
        k++;
    if (!c) {
        fd_bad(out, "missing_field", "requests",
               "requests (an array of solve requests) is required");
        goto done;
    }
    if (!cJSON_IsArray(c)) {
        fd_bad(out, "invalid_type", "requests",
               "requests must be an array of solve requests, not %s", fd_type_name(c));
        goto done;
    }
    *count = cJSON_GetArraySize(c);
    if (*count > HD_BATCH_MAX_ITEMS) {
        fd_bad(out, "invalid_value", "requests", "at most %d requests in one batch, got %d",
               HD_BATCH_MAX_ITEMS, *count);
        goto done;
    }
    *member = k;
    rc = 0;
done:
    cJSON_Delete(root);
    return rc;
}

void hd_batch_limited(const char *json, size_t len, struct cache_db *db, size_t max_reply,
                      hd_reply *out, int *hits, int *misses)
{
    static const char head[] = "{\"results\":[", tail[] = "]}";
    strbuf b = STRBUF_INIT;
    int count = 0, member = 0, full = 0, fail = 0;
    size_t i;

    if (hits)
        *hits = 0;
    if (misses)
        *misses = 0;
    out->http_status = 500;
    out->body = NULL;
    if (parse_batch(json, len, &count, &member, out) < 0)
        return;
    i = ju_skip_ws(json, len, member_value(json, len, member)) + 1; /* '[' */
    sb_put(&b, head, sizeof head - 1);
    for (int k = 0; k < count && !fail && !hd_budget_deferred(); k++) {
        size_t start = ju_skip_ws(json, len, i), end = ju_value_end(json, len, start);
        hd_reply r = {500, NULL, NULL};
        hd_cache_state cs = HD_CACHE_NONE;
        i = ju_skip_ws(json, len, end) + 1; /* ',' or ']' */
        if (!full) {
            hd_batch_item(json + start, end - start, db, 0, &r, &cs);
            /* +2: the comma and the closing bracket still to come */
            if (r.body && b.len + strlen(r.body) + 2 > max_reply) {
                free(r.body);
                full = 1;
            }
        }
        if (full) {
            hd_reply_error(&r, 413, "too_large", "requests",
                           "the batch answer would exceed %zu bytes: item %d and the rest "
                           "were not computed",
                           max_reply, k);
            add_status(&r, 0);
            cs = HD_CACHE_NONE;
        }
        if (hits && cs == HD_CACHE_HIT)
            (*hits)++;
        /* A failed solve was looked up (MISS) but not stored. */
        if (misses && r.http_status == 200 && (cs == HD_CACHE_MISS || cs == HD_CACHE_WRITE_FAILED))
            (*misses)++;
        const char *body = r.body ? r.body : oom_item;
        if (k > 0)
            sb_putc(&b, ',');
        sb_puts(&b, body);
        fail = b.fail;
        free(r.body);
    }
    sb_put(&b, tail, sizeof tail - 1);
    char *text = sb_finish(&b);
    if (!text) {
        hd_reply_error(out, 500, "out_of_memory", NULL, "the batch answer could not be allocated");
        return;
    }
    out->http_status = 200;
    out->body = text;
}

void hd_batch(const char *json, size_t len, struct cache_db *db, hd_reply *out, int *hits,
              int *misses)
{
    hd_batch_limited(json, len, db, HD_BATCH_MAX_REPLY, out, hits, misses);
}
