/*
 * job_store.c - the jobs table in SQLite (job_store.h).
 */
#include "job_store.h"

#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define JOBS_DEF                                                                                   \
    "jobs(id TEXT PRIMARY KEY, path TEXT NOT NULL, state TEXT NOT NULL, accept INTEGER NOT "       \
    "NULL, created REAL NOT NULL, started REAL NOT NULL DEFAULT 0, finished REAL NOT NULL "        \
    "DEFAULT 0, restarts INTEGER NOT NULL DEFAULT 0, body BLOB NOT NULL, status INTEGER NOT "      \
    "NULL DEFAULT 0, ctype TEXT, result BLOB, solves INTEGER NOT NULL DEFAULT 0)"

struct job_store {
    sqlite3 *db;
};

/* Run one statement without results: 0, or -1. */
static int exec(job_store *s, const char *sql)
{
    return sqlite3_exec(s->db, sql, NULL, NULL, NULL) == SQLITE_OK ? 0 : -1;
}

job_store *js_open(const char *path, char *why, size_t whylen)
{
    job_store *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(why, whylen, "out of memory");
        return NULL;
    }
    int rc = sqlite3_open_v2(path, &s->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, NULL);
    if (rc == SQLITE_OK) {
        sqlite3_busy_timeout(s->db, 5000);
        if (exec(s, "PRAGMA journal_mode=WAL") != 0 || exec(s, "PRAGMA synchronous=FULL") != 0 ||
            exec(s, "CREATE TABLE IF NOT EXISTS " JOBS_DEF) != 0 ||
            exec(s, "SELECT id, path, state, accept, created, started, finished, restarts, "
                    "body, status, ctype, result, solves FROM jobs LIMIT 0") != 0)
            rc = SQLITE_ERROR;
    }
    if (rc != SQLITE_OK) {
        snprintf(why, whylen, "%s: %s", path, s->db ? sqlite3_errmsg(s->db) : "cannot open");
        sqlite3_close(s->db);
        free(s);
        return NULL;
    }
    return s;
}

void js_close(job_store *s)
{
    if (!s)
        return;
    sqlite3_close(s->db);
    free(s);
}

const char *js_error(job_store *s)
{
    return s ? sqlite3_errmsg(s->db) : "no job store";
}

static sqlite3_stmt *prepare(job_store *s, const char *sql)
{
    sqlite3_stmt *st = NULL;
    if (sqlite3_prepare_v2(s->db, sql, -1, &st, NULL) != SQLITE_OK)
        return NULL;
    return st;
}

/* Step st to its end and finalize it: the rows changed, or -1. */
static int done(job_store *s, sqlite3_stmt *st)
{
    if (!st)
        return -1;
    int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    return rc == SQLITE_DONE ? sqlite3_changes(s->db) : -1;
}

static void bind_text(sqlite3_stmt *st, int i, const char *t)
{
    if (t)
        sqlite3_bind_text(st, i, t, -1, SQLITE_TRANSIENT);
    else
        sqlite3_bind_null(st, i);
}

static void bind_blob(sqlite3_stmt *st, int i, const char *b, size_t n)
{
    if (b)
        sqlite3_bind_blob64(st, i, n ? b : "", n, SQLITE_TRANSIENT);
    else
        sqlite3_bind_null(st, i);
}

int js_insert(job_store *s, const js_row *r)
{
    sqlite3_stmt *st = prepare(s, "INSERT INTO jobs(id, path, state, accept, created, started, "
                                  "finished, restarts, body, status, ctype, result) VALUES "
                                  "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
    if (!st)
        return -1;
    bind_text(st, 1, r->id);
    bind_text(st, 2, r->path);
    bind_text(st, 3, r->state);
    sqlite3_bind_int(st, 4, r->accept);
    sqlite3_bind_double(st, 5, r->created);
    sqlite3_bind_double(st, 6, r->started);
    sqlite3_bind_double(st, 7, r->finished);
    sqlite3_bind_int(st, 8, r->restarts);
    bind_blob(st, 9, r->body ? r->body : "", r->body_len);
    sqlite3_bind_int(st, 10, r->status);
    bind_text(st, 11, r->ctype);
    bind_blob(st, 12, r->result, r->result_len);
    return done(s, st) == 1 ? 0 : -1;
}

int js_start(job_store *s, const char *id, double t)
{
    sqlite3_stmt *st =
        prepare(s, "UPDATE jobs SET state = 'running', started = ?2 WHERE id = ?1 AND state = "
                   "'queued'");
    if (!st)
        return -1;
    bind_text(st, 1, id);
    sqlite3_bind_double(st, 2, t);
    return done(s, st) < 0 ? -1 : 0;
}

int js_finish(job_store *s, const js_row *r)
{
    sqlite3_stmt *st =
        prepare(s, "UPDATE jobs SET state = ?2, status = ?3, ctype = ?4, result = ?5, finished = "
                   "?6, solves = ?7 WHERE id = ?1 AND state IN ('queued', 'running')");
    if (!st)
        return -1;
    bind_text(st, 1, r->id);
    bind_text(st, 2, r->state);
    sqlite3_bind_int(st, 3, r->status);
    bind_text(st, 4, r->ctype);
    bind_blob(st, 5, r->result, r->result_len);
    sqlite3_bind_double(st, 6, r->finished);
    sqlite3_bind_int64(st, 7, r->solves);
    return done(s, st);
}

int js_requeue(job_store *s, const char *id)
{
    sqlite3_stmt *st =
        prepare(s, "UPDATE jobs SET state = 'queued', started = 0 WHERE id = ?1 AND state = "
                   "'running'");
    if (!st)
        return -1;
    bind_text(st, 1, id);
    return done(s, st) < 0 ? -1 : 0;
}

/* A copy of column i (a text or blob) with a NUL after it, or NULL. */
static char *column_copy(sqlite3_stmt *st, int i, size_t *len)
{
    if (sqlite3_column_type(st, i) == SQLITE_NULL)
        return NULL;
    const void *p = sqlite3_column_blob(st, i);
    size_t n = (size_t)sqlite3_column_bytes(st, i);
    char *c = malloc(n + 1);
    if (c) {
        if (n)
            memcpy(c, p, n);
        c[n] = 0;
    }
    if (len)
        *len = n;
    return c;
}

static void column_name(sqlite3_stmt *st, int i, char *out, size_t cap)
{
    const unsigned char *t = sqlite3_column_text(st, i);
    snprintf(out, cap, "%s", t ? (const char *)t : "");
}

int js_get(job_store *s, const char *id, int with_body, int with_result, js_row *r)
{
    memset(r, 0, sizeof *r);
    sqlite3_stmt *st = prepare(s, "SELECT id, path, state, accept, created, started, finished, "
                                  "restarts, status, ctype, CASE WHEN ?2 THEN body END, CASE "
                                  "WHEN ?3 THEN result END, solves FROM jobs WHERE id = ?1");
    if (!st)
        return -1;
    bind_text(st, 1, id);
    sqlite3_bind_int(st, 2, with_body);
    sqlite3_bind_int(st, 3, with_result);
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        column_name(st, 0, r->id, sizeof r->id);
        column_name(st, 1, r->path, sizeof r->path);
        column_name(st, 2, r->state, sizeof r->state);
        r->accept = sqlite3_column_int(st, 3);
        r->created = sqlite3_column_double(st, 4);
        r->started = sqlite3_column_double(st, 5);
        r->finished = sqlite3_column_double(st, 6);
        r->restarts = sqlite3_column_int(st, 7);
        r->status = sqlite3_column_int(st, 8);
        r->ctype = column_copy(st, 9, NULL);
        r->body = column_copy(st, 10, &r->body_len);
        r->result = column_copy(st, 11, &r->result_len);
        r->solves = (long)sqlite3_column_int64(st, 12);
    }
    sqlite3_finalize(st);
    return rc == SQLITE_ROW ? 1 : rc == SQLITE_DONE ? 0 : -1;
}

int js_delete(job_store *s, const char *id)
{
    sqlite3_stmt *st = prepare(s, "DELETE FROM jobs WHERE id = ?1");
    if (!st)
        return -1;
    bind_text(st, 1, id);
    return done(s, st);
}

#define INTERRUPTED                                                                                \
    "{\"error\":{\"code\":\"interrupted\",\"message\":\"the server stopped while this job "        \
    "ran, more often than it is resumed; submit it again\",\"field\":null}}"

int js_recover(job_store *s, int max_restarts, double now, void (*fn)(void *ctx, const char *id),
               void *ctx)
{
    char sql[512];
    snprintf(sql, sizeof sql,
             "BEGIN IMMEDIATE;"
             "UPDATE jobs SET state = 'failed', status = 503, ctype = NULL, result = CAST('%s' AS "
             "BLOB), finished = %.17g WHERE state = 'running' AND restarts >= %d;"
             "UPDATE jobs SET state = 'queued', started = 0, restarts = restarts + 1 WHERE state "
             "= 'running';"
             "COMMIT",
             INTERRUPTED, now, max_restarts);
    if (exec(s, sql) != 0) {
        exec(s, "ROLLBACK");
        return -1;
    }
    sqlite3_stmt *st = prepare(s, "SELECT id FROM jobs WHERE state = 'queued' ORDER BY created");
    if (!st)
        return -1;
    int n = 0, rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        char id[JS_ID_LEN + 1];
        column_name(st, 0, id, sizeof id);
        fn(ctx, id);
        n++;
    }
    sqlite3_finalize(st);
    return rc == SQLITE_DONE ? n : -1;
}

int js_trim(job_store *s, long keep)
{
    sqlite3_stmt *st = prepare(s, "DELETE FROM jobs WHERE state IN ('done', 'failed', "
                                  "'cancelled') AND id NOT IN (SELECT id FROM jobs WHERE state "
                                  "IN ('done', 'failed', 'cancelled') ORDER BY finished DESC "
                                  "LIMIT ?1)");
    if (!st)
        return -1;
    sqlite3_bind_int64(st, 1, keep);
    return done(s, st);
}

long js_count(job_store *s, const char *state)
{
    sqlite3_stmt *st = prepare(s, "SELECT count(*) FROM jobs WHERE state = ?1");
    if (!st)
        return -1;
    bind_text(st, 1, state);
    long n = sqlite3_step(st) == SQLITE_ROW ? (long)sqlite3_column_int64(st, 0) : -1;
    sqlite3_finalize(st);
    return n;
}

void js_row_free(js_row *r)
{
    free(r->body);
    free(r->ctype);
    free(r->result);
    r->body = r->ctype = r->result = NULL;
}
