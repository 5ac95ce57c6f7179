/*
 * test_cache.c - the SQLite result cache (server/cache.c): round trips,
 * misses, replacement, eviction (bounded, newest kept, across connections),
 * two threads on their own connections, cache_prepare on missing, valid,
 * empty, garbage, truncated, corrupt and foreign files and on a directory
 * where nothing can be created, errors reported instead of aborting, a busy
 * writer waited for, durability of acknowledged commits across SIGKILL, the
 * bound in stored bytes, compressed rows, and the in-place upgrade of a
 * version-1 file.
 * Every test works in its own mkdtemp directory, removed afterwards.
 */
#include <criterion/criterion.h>

#include <dirent.h>
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cache.h"

#define DIR_LEN  256
#define PATH_LEN 512
#define WARN_LEN 1024

static char tdir[DIR_LEN];

static void setup(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(tdir, sizeof tdir, "%s/colimpact-cache-XXXXXX", base && *base ? base : "/tmp");
    cr_assert_not_null(mkdtemp(tdir), "mkdtemp: %s", strerror(errno));
}

/* Removes tdir and everything in it (one level of subdirectories). */
static void remove_tree(const char *dir, int depth)
{
    chmod(dir, 0700);
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    char p[PATH_LEN + 256];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode) && depth < 2)
            remove_tree(p, depth + 1);
        else
            unlink(p);
    }
    closedir(d);
    rmdir(dir);
}

static void teardown(void)
{
    if (tdir[0])
        remove_tree(tdir, 0);
}

TestSuite(cache, .init = setup, .fini = teardown);

/* ---------------------------------------------------------------- helpers */

static void tpath(char *buf, const char *name)
{
    snprintf(buf, PATH_LEN, "%s/%s", tdir, name);
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static void write_file(const char *path, const void *data, size_t len)
{
    FILE *f = fopen(path, "wb");
    cr_assert_not_null(f, "cannot write %s", path);
    cr_assert_eq(fwrite(data, 1, len, f), len);
    cr_assert_eq(fclose(f), 0);
}

static char *read_whole(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    cr_assert_not_null(f, "cannot read %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    cr_assert_not_null(s);
    cr_assert_eq(fread(s, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *len = (size_t)n;
    return s;
}

/* A NUL-free, binary-ish body determined by key: bytes 1..255. */
static size_t body_for(const char *key, char *out, size_t maxlen)
{
    unsigned h = 2166136261u;
    for (const char *k = key; *k; k++)
        h = (h ^ (unsigned char)*k) * 16777619u;
    size_t len = 16 + h % (maxlen - 16);
    for (size_t i = 0; i < len; i++) {
        h = h * 1103515245u + 12345u;
        out[i] = (char)(1 + (h >> 16) % 255);
    }
    return len;
}

static cache_db *prepared(const char *path, long max_rows)
{
    int rebuilt = -1;
    char warn[WARN_LEN];
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "prepare: %s", warn);
    cache_db *c = cache_open(path, max_rows);
    cr_assert_not_null(c, "cache_open %s", path);
    return c;
}

static void put_ok(cache_db *c, const char *key, const char *body, size_t len)
{
    cr_assert_eq(cache_put(c, key, body, len), CACHE_OK, "put %s: %s", key, cache_last_error(c));
}

/* Asserts key -> exactly body[0..len). */
static void expect_body(cache_db *c, const char *key, const char *body, size_t len)
{
    char *got = NULL;
    size_t n = 12345;
    cache_rc rc = cache_get(c, key, &got, &n);
    cr_assert_eq(rc, CACHE_OK, "get %s: rc %d (%s)", key, rc, cache_last_error(c));
    cr_assert_not_null(got);
    cr_assert_eq(n, len, "get %s: %zu bytes, expected %zu", key, n, len);
    cr_assert(memcmp(got, body, len) == 0, "get %s: bytes differ", key);
    cr_assert_eq(got[len], '\0', "get %s: not NUL-terminated", key);
    free(got);
}

static int has_key(cache_db *c, const char *key)
{
    char *got = NULL;
    size_t n = 0;
    cache_rc rc = cache_get(c, key, &got, &n);
    cr_assert(rc == CACHE_OK || rc == CACHE_MISS, "get %s: %s", key, cache_last_error(c));
    free(got);
    return rc == CACHE_OK;
}

/* Puts n keys prefix-0..n-1 with body_for bodies (max 1000 bytes). */
static void fill(cache_db *c, const char *prefix, int n)
{
    char key[64], body[1000];
    for (int i = 0; i < n; i++) {
        snprintf(key, sizeof key, "%s-%d", prefix, i);
        put_ok(c, key, body, body_for(key, body, sizeof body));
    }
}

static void expect_filled(cache_db *c, const char *prefix, int n)
{
    char key[64], body[1000];
    for (int i = 0; i < n; i++) {
        snprintf(key, sizeof key, "%s-%d", prefix, i);
        expect_body(c, key, body, body_for(key, body, sizeof body));
    }
}

/* PRAGMA integrity_check's first row, through a direct connection. */
static void expect_integrity_ok(const char *path)
{
    sqlite3 *db = NULL;
    cr_assert_eq(sqlite3_open_v2(path, &db, SQLITE_OPEN_READWRITE, NULL), SQLITE_OK);
    sqlite3_stmt *st = NULL;
    cr_assert_eq(sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, NULL), SQLITE_OK, "%s",
                 sqlite3_errmsg(db));
    cr_assert_eq(sqlite3_step(st), SQLITE_ROW, "%s", sqlite3_errmsg(db));
    const char *r = (const char *)sqlite3_column_text(st, 0);
    cr_assert_str_eq(r ? r : "(null)", "ok");
    sqlite3_finalize(st);
    sqlite3_close(db);
}

static void exec_sql(const char *path, const char *sql)
{
    sqlite3 *db = NULL;
    cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
    char *err = NULL;
    cr_assert_eq(sqlite3_exec(db, sql, NULL, NULL, &err), SQLITE_OK, "%s: %s", sql, err ? err : "");
    sqlite3_close(db);
}

/* The cache is usable: a put and a get on a new connection. */
static void expect_usable(const char *path)
{
    cache_db *c = cache_open(path, 100);
    cr_assert_not_null(c, "cache_open %s after prepare", path);
    put_ok(c, "usable", "yes", 3);
    expect_body(c, "usable", "yes", 3);
    cache_close(c);
}

/* cache_prepare on a bad file: rebuilt, a one-line warning, the file (with
   its original bytes when orig is given) kept as .corrupt, a usable empty
   cache in its place. */
static void expect_rebuilt(const char *path, const char *orig, size_t orig_len)
{
    int rebuilt = -1;
    char warn[WARN_LEN] = "unset";
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "prepare: %s", warn);
    cr_assert_eq(rebuilt, 1, "not rebuilt (warn: %s)", warn);
    cr_assert_neq(warn[0], '\0', "no warning");
    cr_assert_null(strchr(warn, '\n'), "warning is not one line: %s", warn);
    cr_assert_not_null(strstr(warn, ".corrupt"), "warning does not say where: %s", warn);

    char corrupt[PATH_LEN + 16];
    snprintf(corrupt, sizeof corrupt, "%s.corrupt", path);
    cr_assert(file_exists(corrupt), "%s missing", corrupt);
    if (orig) {
        size_t n;
        char *kept = read_whole(corrupt, &n);
        cr_assert_eq(n, orig_len);
        cr_assert(memcmp(kept, orig, n) == 0, "the .corrupt file is not the original");
        free(kept);
    }
    cache_db *c = cache_open(path, 100);
    cr_assert_not_null(c);
    cr_assert_eq(cache_count(c), 0);
    cache_close(c);
    expect_usable(path);
    expect_integrity_ok(path);
}

/* ------------------------------------------------------------- basic API */

Test(cache, round_trip)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 1000);

    put_ok(c, "k-text", "{\"cr\": 0.68161}", 15);
    expect_body(c, "k-text", "{\"cr\": 0.68161}", 15);

    char bin[4096];
    for (size_t i = 0; i < sizeof bin; i++)
        bin[i] = (char)(1 + (i * 37 + i / 255) % 255); /* every byte value but 0 */
    put_ok(c, "k-binary", bin, sizeof bin);
    expect_body(c, "k-binary", bin, sizeof bin);

    size_t big = 1024 * 1024;
    char *mb = malloc(big);
    cr_assert_not_null(mb);
    for (size_t i = 0; i < big; i++)
        mb[i] = (char)(1 + (i * 7919 + (i >> 11)) % 255);
    put_ok(c, "k-1mb", mb, big);
    expect_body(c, "k-1mb", mb, big);

    put_ok(c, "k-empty", "", 0);
    expect_body(c, "k-empty", "", 0);

    /* A second connection reads the same bytes. */
    cache_db *c2 = cache_open(path, 1000);
    cr_assert_not_null(c2);
    expect_body(c2, "k-1mb", mb, big);
    expect_body(c2, "k-binary", bin, sizeof bin);
    cache_close(c2);
    free(mb);
    cache_close(c);
}

Test(cache, miss)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 10);
    char *body = (char *)"sentinel";
    size_t len = 99;
    cr_assert_eq(cache_get(c, "absent", &body, &len), CACHE_MISS);
    cr_assert_null(body);
    cr_assert_eq(len, 0);
    put_ok(c, "present", "x", 1);
    cr_assert_eq(cache_get(c, "absent", &body, &len), CACHE_MISS);
    cr_assert_eq(cache_get(c, "presen", &body, &len), CACHE_MISS);
    cr_assert_eq(cache_get(c, "present ", &body, &len), CACHE_MISS);
    cache_close(c);
}

Test(cache, replace)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 10);
    put_ok(c, "k", "first body", 10);
    put_ok(c, "other", "o", 1);
    put_ok(c, "k", "second", 6);
    expect_body(c, "k", "second", 6);
    expect_body(c, "other", "o", 1);
    cr_assert_eq(cache_count(c), 2);
    cache_close(c);
}

Test(cache, count)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 1000);
    cr_assert_eq(cache_count(c), 0);
    fill(c, "n", 3);
    cr_assert_eq(cache_count(c), 3);
    put_ok(c, "n-1", "again", 5);
    cr_assert_eq(cache_count(c), 3);
    fill(c, "m", 100);
    cr_assert_eq(cache_count(c), 103);
    cache_close(c);
    /* Persisted: a new connection counts the same. */
    c = cache_open(path, 1000);
    cr_assert_not_null(c);
    cr_assert_eq(cache_count(c), 103);
    cache_close(c);
}

/* The totals a put leaves (cache_put_totals, the writer's gauges): rows
   added (new less evicted, a replacement none) add up to cache_count, and
   the bytes are cache_stored_bytes. */
Test(cache, put_totals_follow_the_table)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 20);
    long long added = 0, bytes = 0, rows = 0;
    cache_put_totals(c, &added, &bytes);
    cr_assert_eq(bytes, -1, "bytes before any commit: %lld", bytes);
    char key[64], body[300];
    for (int i = 0; i < 60; i++) {
        snprintf(key, sizeof key, "t-%d", i % 45); /* some replaced */
        put_ok(c, key, body, body_for(key, body, sizeof body));
        cache_put_totals(c, &added, &bytes);
        rows += added;
        cr_assert_eq(rows, cache_count(c), "after put %d: %lld rows kept, %ld counted", i, rows,
                     cache_count(c));
        cr_assert_eq(bytes, cache_stored_bytes(c));
    }
    cache_close(c);
}

/* ---------------------------------------------------------------- eviction */

Test(cache, eviction_bounded_keeps_newest)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    const long max = 50;
    cache_db *c = prepared(path, max);
    char key[64], body[1000];
    const int n = 500;
    for (int i = 0; i < n; i++) {
        snprintf(key, sizeof key, "e-%d", i);
        put_ok(c, key, body, body_for(key, body, sizeof body));
        long rows = cache_count(c);
        cr_assert(rows >= 1 && rows <= max, "after put %d: %ld rows (max %ld)", i, rows, max);
        cr_assert(i < max || rows >= max - max / 10, "after put %d: evicted down to %ld rows", i,
                  rows);
        cr_assert(has_key(c, key), "the newest row %s was evicted", key);
    }
    /* What is left is a suffix of the insertion order: the newest rows, and
       at least 90% of max (the batch goes down to 90%, no further). */
    int first = -1;
    for (int i = 0; i < n; i++) {
        snprintf(key, sizeof key, "e-%d", i);
        int has = has_key(c, key);
        if (has && first < 0)
            first = i;
        cr_assert(first < 0 || has, "row %d missing, yet %d (older) kept", i, first);
    }
    long rows = cache_count(c);
    cr_assert_eq(rows, n - first);
    cr_assert(rows >= max - max / 10, "evicted too much: %ld rows left of max %ld", rows, max);
    for (int i = first; i < n; i++) {
        snprintf(key, sizeof key, "e-%d", i);
        expect_body(c, key, body, body_for(key, body, sizeof body));
    }
    cache_close(c);
}

Test(cache, eviction_replaced_key_counts_as_new)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 50);
    fill(c, "r", 50);
    put_ok(c, "r-0", "fresh", 5); /* r-0 is now the newest */
    fill(c, "s", 10);             /* past 50 rows: eviction */
    cr_assert(cache_count(c) <= 50);
    expect_body(c, "r-0", "fresh", 5);
    cr_assert(!has_key(c, "r-1"), "r-1, the oldest, survived eviction");
    cr_assert(has_key(c, "s-9"));
    cache_close(c);
}

Test(cache, eviction_max_rows_one)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 1);
    char key[32];
    for (int i = 0; i < 20; i++) {
        snprintf(key, sizeof key, "one-%d", i);
        put_ok(c, key, key, strlen(key));
        cr_assert_eq(cache_count(c), 1);
        expect_body(c, key, key, strlen(key));
    }
    cache_close(c);
}

/* The bound holds for the table, not per connection. */
Test(cache, eviction_across_connections)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    const long max = 20;
    cache_db *a = prepared(path, max);
    cache_db *b = cache_open(path, max);
    cr_assert_not_null(b);
    char key[32];
    for (int i = 0; i < 300; i++) {
        cache_db *w = i % 3 ? a : b;
        snprintf(key, sizeof key, "x-%d", i);
        put_ok(w, key, key, strlen(key));
        long ra = cache_count(a), rb = cache_count(b);
        cr_assert_eq(ra, rb);
        cr_assert(ra >= 1 && ra <= max, "after put %d: %ld rows (max %ld)", i, ra, max);
    }
    cr_assert(has_key(a, "x-299") && has_key(b, "x-298"));
    cache_close(a);
    cache_close(b);
}

/* ------------------------------------------------------------ byte bound */

/* One integer from a query on a direct connection. */
static long long sql_int(const char *path, const char *sql)
{
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    cr_assert_eq(sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    cr_assert_eq(sqlite3_prepare_v2(db, sql, -1, &st, NULL), SQLITE_OK, "%s: %s", sql,
                 sqlite3_errmsg(db));
    cr_assert_eq(sqlite3_step(st), SQLITE_ROW, "%s: %s", sql, sqlite3_errmsg(db));
    long long v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(db);
    return v;
}

#define SUM_SIZES "SELECT coalesce(sum(length(CAST(key AS BLOB)) + length(body)), 0) FROM results"

/* Keys plus stored bodies stay within the bound after every put, the count
   kept is exact, and what is kept is the newest rows, down to no less than
   90% of the bound minus one row. */
Test(cache, byte_bound_keeps_newest)
{
    char path[PATH_LEN];
    tpath(path, "bytes.db");
    const long long max = 100000;
    cache_db *c = prepared(path, 1000000);
    cache_limit_bytes(c, max);
    char key[64], body[1000];
    const int n = 600;
    for (int i = 0; i < n; i++) {
        snprintf(key, sizeof key, "b-%d", i);
        put_ok(c, key, body, body_for(key, body, sizeof body));
        long long stored = cache_stored_bytes(c);
        cr_assert(stored > 0 && stored <= max, "after put %d: %lld bytes stored (max %lld)", i,
                  stored, max);
        cr_assert(has_key(c, key), "the newest row %s was evicted", key);
        if (i % 97 == 0)
            cr_assert_eq(stored, sql_int(path, SUM_SIZES), "after put %d", i);
    }
    cr_assert_eq(cache_stored_bytes(c), sql_int(path, SUM_SIZES));
    int first = -1;
    for (int i = 0; i < n; i++) {
        snprintf(key, sizeof key, "b-%d", i);
        int has = has_key(c, key);
        if (has && first < 0)
            first = i;
        cr_assert(first < 0 || has, "row %d missing, yet %d (older) kept", i, first);
    }
    cr_assert(first > 0, "nothing was evicted");
    long long stored = cache_stored_bytes(c);
    cr_assert(stored >= max - max / 10 - 1100, "evicted too much: %lld bytes left of %lld", stored,
              max);
    cache_close(c);
}

/* One transaction far over the bound: still within it after the commit,
   the newest rows of the batch kept. */
Test(cache, byte_bound_one_large_batch)
{
    char path[PATH_LEN];
    tpath(path, "batch.db");
    const long long max = 50000;
    cache_db *c = prepared(path, 1000000);
    cache_limit_bytes(c, max);
    enum { N = 300 };
    static char keys[N][32], bodies[N][1000];
    cache_item items[N];
    for (int i = 0; i < N; i++) {
        snprintf(keys[i], sizeof keys[i], "big-%d", i);
        items[i] = (cache_item){keys[i], bodies[i], body_for(keys[i], bodies[i], sizeof bodies[i])};
    }
    cr_assert_eq(cache_put_batch(c, items, N), CACHE_OK, "%s", cache_last_error(c));
    long long stored = cache_stored_bytes(c);
    cr_assert(stored <= max && stored >= max - max / 10 - 1100, "%lld bytes stored (max %lld)",
              stored, max);
    cr_assert_eq(stored, sql_int(path, SUM_SIZES));
    expect_body(c, keys[N - 1], bodies[N - 1], items[N - 1].len);
    cr_assert(!has_key(c, keys[0]));
    cache_close(c);
}

/* A replaced row's old bytes leave the count. */
Test(cache, byte_count_replacement)
{
    char path[PATH_LEN];
    tpath(path, "repl.db");
    cache_db *c = prepared(path, 100);
    put_ok(c, "k", "0123456789", 10);
    cr_assert_eq(cache_stored_bytes(c), 11);
    put_ok(c, "k", "01234", 5);
    cr_assert_eq(cache_stored_bytes(c), 6);
    put_ok(c, "other", "x", 1);
    cr_assert_eq(cache_stored_bytes(c), 12);
    cache_close(c);
    /* cache_prepare recounts: a count put out of step by hand is repaired. */
    exec_sql(path, "UPDATE meta SET value = '999' WHERE name = 'stored_bytes'");
    c = prepared(path, 100);
    cr_assert_eq(cache_stored_bytes(c), 12);
    cache_close(c);
}

/* ------------------------------------------------------------- compression */

/* A JSON answer-like body: compressible, as the real ones are. */
static size_t json_like(int seed, char *out, size_t cap)
{
    size_t n = (size_t)snprintf(out, cap, "{\"seed\":%d,\"history\":[", seed);
    for (int i = 0; n + 64 < cap && i < 2000; i++)
        n += (size_t)snprintf(out + n, cap - n, "%s{\"tau\":%.6f,\"w\":%.9f}", i ? "," : "",
                              i * 0.01, 1e-3 * (double)((i * 7919 + seed) % 1000));
    n += (size_t)snprintf(out + n, cap - n, "],\"cached\":false}");
    return n;
}

Test(cache, compressible_bodies_stored_compressed)
{
    char path[PATH_LEN];
    tpath(path, "z.db");
    cache_db *c = prepared(path, 100);
    static char body[60000];
    size_t len = json_like(7, body, sizeof body);
    cr_assert(len > 30000);
    put_ok(c, "json", body, len);
    put_ok(c, "tiny", "{}", 2);
    expect_body(c, "json", body, len);
    expect_body(c, "tiny", "{}", 2);
    cr_assert_eq(sql_int(path, "SELECT enc FROM results WHERE key = 'json'"), 1);
    cr_assert_eq(sql_int(path, "SELECT enc FROM results WHERE key = 'tiny'"), 0);
    long long stored = sql_int(path, "SELECT length(body) FROM results WHERE key = 'json'");
    cr_assert(stored < (long long)len / 2, "%lld stored bytes for a %zu-byte JSON body", stored,
              len);
    /* A damaged frame is an error, not a crash nor a wrong answer. */
    exec_sql(path, "UPDATE results SET body = substr(body, 1, 40) WHERE key = 'json'");
    char *got = NULL;
    size_t n = 0;
    cr_assert_eq(cache_get(c, "json", &got, &n), CACHE_ERR);
    cr_assert_null(got);
    cache_close(c);
}

/* --------------------------------------------------------------- upgrade */

#define V1_SCHEMA                                                                                  \
    "CREATE TABLE results(id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, body BLOB NOT "        \
    "NULL, created INTEGER NOT NULL);"                                                             \
    "CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);"                               \
    "INSERT INTO meta VALUES ('schema_version', '1');"

/* A version-1 file, as the old code wrote it (raw bodies, WAL), with rows
   v1-0..n-1 whose bodies are body_for's, inserted through SQLite's own
   binding as the old cache_put did. */
static void make_v1(const char *path, int n)
{
    exec_sql(path, "PRAGMA journal_mode=WAL;" V1_SCHEMA);
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
    cr_assert_eq(sqlite3_prepare_v2(db,
                                    "INSERT INTO results(key, body, created) VALUES (?1, ?2, 0)",
                                    -1, &st, NULL),
                 SQLITE_OK);
    char key[64], body[1000];
    for (int i = 0; i < n; i++) {
        snprintf(key, sizeof key, "v1-%d", i);
        size_t len = body_for(key, body, sizeof body);
        sqlite3_bind_text(st, 1, key, -1, SQLITE_TRANSIENT);
        sqlite3_bind_blob(st, 2, body, (int)len, SQLITE_TRANSIENT);
        cr_assert_eq(sqlite3_step(st), SQLITE_DONE, "%s", sqlite3_errmsg(db));
        sqlite3_reset(st);
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
}

Test(cache, upgrade_v1_in_place)
{
    char path[PATH_LEN];
    tpath(path, "v1.db");
    make_v1(path, 40);
    long long v1_bytes = sql_int(path, SUM_SIZES);

    int rebuilt = -1;
    char warn[WARN_LEN] = "unset";
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
    cr_assert_eq(rebuilt, 0, "a version-1 file was rebuilt, not upgraded: %s", warn);
    cr_assert_str_eq(warn, "");
    char corrupt[PATH_LEN + 16];
    snprintf(corrupt, sizeof corrupt, "%s.corrupt", path);
    cr_assert(!file_exists(corrupt));
    cr_assert_eq(sql_int(path, "SELECT CAST(value AS INTEGER) FROM meta "
                               "WHERE name = 'schema_version'"),
                 2);
    cr_assert_eq(sql_int(path, "SELECT count(*) FROM results WHERE enc = 0"), 40);
    cr_assert_eq(sql_int(path, "SELECT count(*) FROM sqlite_schema WHERE name = 'results_v1'"), 0);
    /* The old table's pages went back (VACUUM), not left free in the file. */
    cr_assert_eq(sql_int(path, "PRAGMA freelist_count"), 0);
    expect_integrity_ok(path);

    cache_db *c = cache_open(path, 45);
    cr_assert_not_null(c);
    cr_assert_eq(cache_count(c), 40);
    cr_assert_eq(cache_stored_bytes(c), v1_bytes);
    char key[64], body[1000];
    for (int i = 0; i < 40; i++) { /* every old row hits, byte for byte */
        snprintf(key, sizeof key, "v1-%d", i);
        expect_body(c, key, body, body_for(key, body, sizeof body));
    }
    /* The age order survived: new rows evict the oldest old ones first. */
    fill(c, "new", 10);
    cr_assert(!has_key(c, "v1-0"), "the oldest version-1 row outlived the eviction");
    cr_assert(has_key(c, "v1-39") && has_key(c, "new-9"));
    cr_assert_eq(cache_stored_bytes(c), sql_int(path, SUM_SIZES));
    cache_close(c);

    /* A second start finds version 2 and leaves it be. */
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
    cr_assert_eq(rebuilt, 0);
    c = cache_open(path, 45);
    cr_assert(has_key(c, "v1-39"));
    cache_close(c);
}

/* ----------------------------------------------------------------- threads */

#define THREAD_PUTS 2000

typedef struct {
    const char *path;
    int id;
    int errors;     /* CACHE_ERR anywhere, or cache_open failed */
    int mismatches; /* a get that returned other bytes */
    int own_misses; /* a get of a key this thread had just stored */
    char first_error[256];
} worker;

static void note_error(worker *w, cache_db *c, const char *what)
{
    if (w->errors++ == 0)
        snprintf(w->first_error, sizeof w->first_error, "%s: %s", what, cache_last_error(c));
}

static void check_get(worker *w, cache_db *c, const char *key, int must_exist)
{
    char expect[1000];
    size_t elen = body_for(key, expect, sizeof expect);
    char *got = NULL;
    size_t n = 0;
    cache_rc rc = cache_get(c, key, &got, &n);
    if (rc == CACHE_ERR)
        note_error(w, c, "cache_get");
    else if (rc == CACHE_MISS && must_exist)
        w->own_misses++;
    else if (rc == CACHE_OK && (n != elen || memcmp(got, expect, n) != 0 || got[n] != '\0'))
        w->mismatches++;
    free(got);
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    cache_db *c = cache_open(w->path, 1000000);
    if (!c) {
        w->errors++;
        snprintf(w->first_error, sizeof w->first_error, "cache_open failed");
        return NULL;
    }
    char key[64], other[64], body[1000];
    for (int i = 0; i < THREAD_PUTS; i++) {
        snprintf(key, sizeof key, "t%d-%d", w->id, i);
        size_t len = body_for(key, body, sizeof body);
        if (cache_put(c, key, body, len) != CACHE_OK)
            note_error(w, c, "cache_put");
        check_get(w, c, key, 1);
        snprintf(other, sizeof other, "t%d-%d", 1 - w->id, i); /* may not be there yet */
        check_get(w, c, other, 0);
    }
    cache_close(c);
    return NULL;
}

Test(cache, two_threads_own_connections, .timeout = 300)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    int rebuilt;
    char warn[WARN_LEN];
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);

    worker w[2];
    pthread_t th[2];
    for (int t = 0; t < 2; t++) {
        memset(&w[t], 0, sizeof w[t]);
        w[t].path = path;
        w[t].id = t;
        cr_assert_eq(pthread_create(&th[t], NULL, worker_main, &w[t]), 0);
    }
    for (int t = 0; t < 2; t++)
        cr_assert_eq(pthread_join(th[t], NULL), 0);
    for (int t = 0; t < 2; t++) {
        cr_expect_eq(w[t].errors, 0, "thread %d: %d errors, first: %s", t, w[t].errors,
                     w[t].first_error);
        cr_expect_eq(w[t].mismatches, 0, "thread %d: %d wrong bodies", t, w[t].mismatches);
        cr_expect_eq(w[t].own_misses, 0, "thread %d: %d own rows not found", t, w[t].own_misses);
    }

    cache_db *c = cache_open(path, 1000000);
    cr_assert_not_null(c);
    cr_assert_eq(cache_count(c), 2 * THREAD_PUTS);
    expect_filled(c, "t0", THREAD_PUTS);
    expect_filled(c, "t1", THREAD_PUTS);
    cache_close(c);
    expect_integrity_ok(path);
}

/* A writer that holds the lock for a while is waited for, not failed. */
typedef struct {
    const char *path;
    int ready[2]; /* pipe: the lock is held */
    int ok;
} locker;

static void *locker_main(void *arg)
{
    locker *l = arg;
    sqlite3 *db = NULL;
    char c = 1;
    if (sqlite3_open(l->path, &db) == SQLITE_OK &&
        sqlite3_exec(db,
                     "BEGIN IMMEDIATE; INSERT INTO results(created, size, enc, key, body) "
                     "VALUES (0, 7, 0, 'locker', x'41')",
                     NULL, NULL, NULL) == SQLITE_OK) {
        l->ok = 1;
        c = 0;
    }
    if (write(l->ready[1], &c, 1) != 1)
        l->ok = 0;
    if (l->ok) {
        struct timespec pause = {0, 300 * 1000 * 1000};
        nanosleep(&pause, NULL);
        if (sqlite3_exec(db, "COMMIT", NULL, NULL, NULL) != SQLITE_OK)
            l->ok = 0;
    }
    sqlite3_close(db);
    return NULL;
}

Test(cache, busy_writer_is_waited_for)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 100);
    locker l = {.path = path};
    cr_assert_eq(pipe(l.ready), 0);
    pthread_t th;
    cr_assert_eq(pthread_create(&th, NULL, locker_main, &l), 0);
    char flag = 1;
    cr_assert_eq(read(l.ready[0], &flag, 1), 1);
    cr_assert_eq(flag, 0, "the locker thread could not take the write lock");
    put_ok(c, "waited", "w", 1); /* blocks until the locker commits */
    cr_assert_eq(pthread_join(th, NULL), 0);
    cr_assert_eq(l.ok, 1);
    expect_body(c, "waited", "w", 1);
    expect_body(c, "locker", "A", 1);
    close(l.ready[0]);
    close(l.ready[1]);
    cache_close(c);
}

/* ------------------------------------------------------------------ errors */

Test(cache, errors_reported_not_fatal)
{
    char path[PATH_LEN], missing[PATH_LEN];
    tpath(path, "c.db");
    tpath(missing, "never-prepared.db");
    cr_assert_null(cache_open(missing, 10), "cache_open must not create a file");
    cr_assert(!file_exists(missing));
    cache_close(NULL);
    cr_assert_not_null(cache_last_error(NULL));
    cr_assert_eq(cache_count(NULL), -1);

    cache_db *c = prepared(path, 10);
    cr_assert_null(cache_open(path, 0), "max_rows must be > 0");
    put_ok(c, "k", "v", 1);

    /* The table disappears under the connection: every call reports. */
    exec_sql(path, "DROP TABLE results");
    char *body = NULL;
    size_t len = 0;
    cr_assert_eq(cache_put(c, "k2", "v", 1), CACHE_ERR);
    cr_assert_not_null(strstr(cache_last_error(c), "no such table"), "error: %s",
                       cache_last_error(c));
    cr_assert_eq(cache_get(c, "k", &body, &len), CACHE_ERR);
    cr_assert_null(body);
    cr_assert_neq(cache_last_error(c)[0], '\0');
    cr_assert_eq(cache_count(c), -1);
    cache_close(c);

    /* prepare notices (foreign schema now) and rebuilds. */
    expect_rebuilt(path, NULL, 0);
}

/* ------------------------------------------------------------ cache_prepare */

Test(cache, prepare_missing_file)
{
    char path[PATH_LEN];
    tpath(path, "new.db");
    cr_assert(!file_exists(path));
    int rebuilt = -1;
    char warn[WARN_LEN] = "unset";
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
    cr_assert_eq(rebuilt, 0);
    cr_assert_str_eq(warn, "");
    cr_assert(file_exists(path));
    expect_usable(path);
    expect_integrity_ok(path);

    /* In WAL mode. */
    char mode[16] = "";
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
    cr_assert_eq(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, NULL), SQLITE_OK);
    cr_assert_eq(sqlite3_step(st), SQLITE_ROW);
    snprintf(mode, sizeof mode, "%s", (const char *)sqlite3_column_text(st, 0));
    sqlite3_finalize(st);
    sqlite3_close(db);
    cr_assert_str_eq(mode, "wal");
}

Test(cache, prepare_valid_file_kept)
{
    char path[PATH_LEN];
    tpath(path, "c.db");
    cache_db *c = prepared(path, 1000);
    fill(c, "v", 200);
    cache_close(c);
    for (int round = 0; round < 2; round++) {
        int rebuilt = -1;
        char warn[WARN_LEN] = "unset";
        cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
        cr_assert_eq(rebuilt, 0, "a valid cache was rebuilt: %s", warn);
        cr_assert_str_eq(warn, "");
    }
    char corrupt[PATH_LEN + 16];
    snprintf(corrupt, sizeof corrupt, "%s.corrupt", path);
    cr_assert(!file_exists(corrupt));
    c = cache_open(path, 1000);
    cr_assert_not_null(c);
    cr_assert_eq(cache_count(c), 200);
    expect_filled(c, "v", 200);
    cache_close(c);
}

Test(cache, prepare_empty_file_is_new)
{
    char path[PATH_LEN];
    tpath(path, "empty.db");
    write_file(path, "", 0);
    int rebuilt = -1;
    char warn[WARN_LEN];
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
    cr_assert_eq(rebuilt, 0);
    expect_usable(path);
}

Test(cache, prepare_garbage_file)
{
    char path[PATH_LEN], wal[PATH_LEN + 8], cwal[PATH_LEN + 16];
    tpath(path, "garbage.db");
    char junk[10000];
    for (size_t i = 0; i < sizeof junk; i++)
        junk[i] = "this is not a database, just text. "[i % 35];
    write_file(path, junk, sizeof junk);
    snprintf(wal, sizeof wal, "%s-wal", path);
    write_file(wal, "stale wal junk", 14);

    expect_rebuilt(path, junk, sizeof junk);

    snprintf(cwal, sizeof cwal, "%s.corrupt-wal", path);
    cr_assert(file_exists(cwal), "the -wal was not moved with the database");
    size_t n;
    char *kept = read_whole(cwal, &n);
    cr_assert(n == 14 && memcmp(kept, "stale wal junk", 14) == 0);
    free(kept);

    /* SQLite reads a 1-byte file as an empty database: still garbage here. */
    char tiny[PATH_LEN];
    tpath(tiny, "tiny.db");
    write_file(tiny, "x", 1);
    expect_rebuilt(tiny, "x", 1);

    /* A second bad file replaces the first .corrupt. */
    write_file(path, "more garbage, longer than before", 32);
    expect_rebuilt(path, "more garbage, longer than before", 32);
    snprintf(cwal, sizeof cwal, "%s.corrupt-wal", path);
    cr_assert(!file_exists(cwal), "an old .corrupt-wal pairs with the new .corrupt");
}

/* A SQLite header whose schema format number (offset 44) is past what
   SQLite reads: "unsupported file format", moved aside and rebuilt like a
   corrupt file (found by fuzz_cache). */
Test(cache, prepare_unsupported_format_file)
{
    char path[PATH_LEN];
    tpath(path, "format.db");
    cache_db *c = prepared(path, 1000);
    fill(c, "row", 10);
    cache_close(c);
    size_t n;
    char *bytes = read_whole(path, &n);
    cr_assert(n >= 100 && memcmp(bytes, "SQLite format 3", 16) == 0);
    bytes[44] = 0x02, bytes[45] = 0x0b, bytes[46] = 0x0b, bytes[47] = 0x0b;
    write_file(path, bytes, n);
    expect_rebuilt(path, bytes, n);
    free(bytes);
}

/* A database with rows, closed (checkpointed, no -wal left); returns its size. */
static off_t make_db_with_rows(const char *path, int rows)
{
    cache_db *c = prepared(path, 100000);
    fill(c, "row", rows);
    cache_close(c);
    char wal[PATH_LEN + 8];
    snprintf(wal, sizeof wal, "%s-wal", path);
    cr_assert(!file_exists(wal), "the -wal survived the last close");
    struct stat st;
    cr_assert_eq(stat(path, &st), 0);
    return st.st_size;
}

Test(cache, prepare_truncated_file)
{
    char path[PATH_LEN];
    tpath(path, "trunc.db");
    off_t size = make_db_with_rows(path, 2000);
    cr_assert(size > 100000, "database too small to truncate meaningfully: %lld", (long long)size);
    cr_assert_eq(truncate(path, size / 2), 0);

    int rebuilt = -1;
    char warn[WARN_LEN] = "unset";
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
    cr_assert(rebuilt == 0 || rebuilt == 1);
    if (rebuilt) {
        cr_assert_neq(warn[0], '\0');
        char corrupt[PATH_LEN + 16];
        snprintf(corrupt, sizeof corrupt, "%s.corrupt", path);
        cr_assert(file_exists(corrupt));
        struct stat st;
        cr_assert_eq(stat(corrupt, &st), 0);
        cr_assert_eq(st.st_size, size / 2, "the .corrupt file is not the truncated one");
    }
    expect_integrity_ok(path);
    expect_usable(path);
}

Test(cache, prepare_corrupt_page)
{
    char path[PATH_LEN];
    tpath(path, "corrupt.db");
    make_db_with_rows(path, 2000);

    /* Overwrite the root page of the results table with junk. */
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
    cr_assert_eq(sqlite3_prepare_v2(db,
                                    "SELECT rootpage, (SELECT page_size FROM pragma_page_size) "
                                    "FROM sqlite_schema WHERE name = 'results'",
                                    -1, &st, NULL),
                 SQLITE_OK, "%s", sqlite3_errmsg(db));
    cr_assert_eq(sqlite3_step(st), SQLITE_ROW);
    long root = (long)sqlite3_column_int64(st, 0), page = (long)sqlite3_column_int64(st, 1);
    sqlite3_finalize(st);
    sqlite3_close(db);
    cr_assert(root > 1 && page >= 512);

    FILE *f = fopen(path, "r+b");
    cr_assert_not_null(f);
    cr_assert_eq(fseek(f, (root - 1) * page, SEEK_SET), 0);
    char junk[256];
    memset(junk, 0xA5, sizeof junk);
    cr_assert_eq(fwrite(junk, 1, sizeof junk, f), sizeof junk);
    cr_assert_eq(fclose(f), 0);

    expect_rebuilt(path, NULL, 0);
}

Test(cache, prepare_foreign_schema)
{
    static const char *const schemas[] = {
        /* another application's table called results */
        "CREATE TABLE results(id INTEGER PRIMARY KEY, payload TEXT);"
        "INSERT INTO results(payload) VALUES ('theirs');",
        /* no table of ours at all */
        "CREATE TABLE users(name TEXT, email TEXT);"
        "INSERT INTO users VALUES ('a', 'b');",
        /* our tables, another schema version */
        "CREATE TABLE results(id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, body BLOB NOT "
        "NULL, created INTEGER NOT NULL);"
        "CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "INSERT INTO meta VALUES ('schema_version', '2');",
        /* our current tables, a future schema version */
        "CREATE TABLE results(id INTEGER PRIMARY KEY, created INTEGER NOT NULL, size INTEGER NOT "
        "NULL, enc INTEGER NOT NULL, key TEXT NOT NULL UNIQUE, body BLOB NOT NULL);"
        "CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "INSERT INTO meta VALUES ('schema_version', '3');",
        /* our tables without the meta row */
        "CREATE TABLE results(id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, body BLOB NOT "
        "NULL, created INTEGER NOT NULL);"
        "CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);",
    };
    for (size_t i = 0; i < sizeof schemas / sizeof schemas[0]; i++) {
        char name[32], path[PATH_LEN];
        snprintf(name, sizeof name, "foreign-%zu.db", i);
        tpath(path, name);
        exec_sql(path, schemas[i]);
        size_t n;
        char *orig = read_whole(path, &n);
        expect_rebuilt(path, orig, n);
        free(orig);
    }

    /* Our schema with an extra table of someone else's. */
    char path[PATH_LEN];
    tpath(path, "extra.db");
    cache_db *c = prepared(path, 10);
    cache_close(c);
    exec_sql(path, "CREATE TABLE intruder(x)");
    expect_rebuilt(path, NULL, 0);

    /* The foreign data is still there in the .corrupt file. */
    char corrupt[PATH_LEN + 16];
    tpath(path, "foreign-0.db");
    snprintf(corrupt, sizeof corrupt, "%s.corrupt", path);
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    cr_assert_eq(sqlite3_open_v2(corrupt, &db, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    cr_assert_eq(sqlite3_prepare_v2(db, "SELECT payload FROM results", -1, &st, NULL), SQLITE_OK,
                 "%s", sqlite3_errmsg(db));
    cr_assert_eq(sqlite3_step(st), SQLITE_ROW);
    cr_assert_str_eq((const char *)sqlite3_column_text(st, 0), "theirs");
    sqlite3_finalize(st);
    sqlite3_close(db);
}

Test(cache, prepare_unwritable_location)
{
    char path[PATH_LEN];
    int rebuilt = -1;
    char warn[WARN_LEN] = "";

    /* A directory that does not exist: nothing can be created, for anyone. */
    tpath(path, "no-such-dir/c.db");
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), -1);
    cr_assert_eq(rebuilt, 0);
    cr_assert_neq(warn[0], '\0', "no reason given");
    cr_assert_null(strchr(warn, '\n'));

    if (geteuid() == 0) {
        cr_log_info("running as root: the read-only directory checks are skipped");
        return;
    }
    char dir[PATH_LEN], rpath[PATH_LEN + 16];
    tpath(dir, "ro");
    cr_assert_eq(mkdir(dir, 0755), 0);

    /* A garbage file in a directory where it cannot be moved aside. */
    char bad[PATH_LEN + 16];
    snprintf(bad, sizeof bad, "%s/bad.db", dir);
    write_file(bad, "garbage garbage garbage", 23);
    cr_assert_eq(chmod(dir, 0555), 0);

    snprintf(rpath, sizeof rpath, "%s/c.db", dir);
    warn[0] = '\0';
    cr_assert_eq(cache_prepare(rpath, &rebuilt, warn, sizeof warn), -1);
    cr_assert_neq(warn[0], '\0', "no reason given");
    cr_assert(!file_exists(rpath));

    warn[0] = '\0';
    rebuilt = -1;
    cr_assert_eq(cache_prepare(bad, &rebuilt, warn, sizeof warn), -1);
    cr_assert_eq(rebuilt, 0);
    cr_assert_neq(warn[0], '\0', "no reason given");
    size_t n;
    char *still = read_whole(bad, &n);
    cr_assert(n == 23 && memcmp(still, "garbage garbage garbage", 23) == 0);
    free(still);
    chmod(dir, 0755);
}

/* ------------------------------------------------------- crash durability */

#define CRASH_COMMITTED 500

static atomic_int crash_done;
static int crash_kill_after;

static void *killer_main(void *arg)
{
    (void)arg;
    while (atomic_load(&crash_done) < crash_kill_after)
        sched_yield();
    kill(getpid(), SIGKILL); /* the main thread is inside a cache_put */
    return NULL;
}

/* The child: puts rows base, base+1, ... reporting each committed one on fd,
   until its killer thread kills it.  Never returns. */
static void crash_child(const char *path, int fd, int base, int kill_after)
{
    cache_db *c = cache_open(path, 1000000);
    if (!c)
        _exit(10);
    atomic_store(&crash_done, 0);
    crash_kill_after = kill_after;
    pthread_t th;
    if (pthread_create(&th, NULL, killer_main, NULL) != 0)
        _exit(11);
    char key[64], body[4000];
    for (int i = base;; i++) {
        snprintf(key, sizeof key, "crash-%d", i);
        size_t len = body_for(key, body, sizeof body);
        if (cache_put(c, key, body, len) != CACHE_OK)
            _exit(12);
        if (write(fd, &i, sizeof i) != (ssize_t)sizeof i)
            _exit(13);
        atomic_fetch_add(&crash_done, 1);
    }
}

Test(cache, crash_keeps_acknowledged_commits, .timeout = 300)
{
    char path[PATH_LEN];
    tpath(path, "crash.db");
    int rebuilt;
    char warn[WARN_LEN];
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);

    int *acked = NULL;
    size_t nacked = 0, cap = 0;
    for (int round = 0; round < 3; round++) {
        int fds[2];
        cr_assert_eq(pipe(fds), 0);
        fflush(NULL);
        pid_t pid = fork();
        cr_assert_neq(pid, -1);
        if (pid == 0) {
            close(fds[0]);
            crash_child(path, fds[1], round * 100000, CRASH_COMMITTED + 50 + 37 * round);
        }
        close(fds[1]);
        size_t before = nacked;
        int i;
        ssize_t r;
        while ((r = read(fds[0], &i, sizeof i)) == (ssize_t)sizeof i) {
            if (nacked == cap) {
                cap = cap ? 2 * cap : 1024;
                acked = realloc(acked, cap * sizeof *acked);
                cr_assert_not_null(acked);
            }
            acked[nacked++] = i;
        }
        cr_assert_eq(r, 0, "partial report from the child");
        close(fds[0]);
        int status = 0;
        cr_assert_eq(waitpid(pid, &status, 0), pid);
        cr_assert(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL,
                  "round %d: the child did not die by SIGKILL (exit status %d)", round,
                  WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        cr_assert(nacked - before >= CRASH_COMMITTED, "round %d: only %zu commits", round,
                  nacked - before);

        /* After the crash: no rebuild, intact, every acknowledged row there. */
        rebuilt = -1;
        cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
        cr_assert_eq(rebuilt, 0, "round %d: rebuilt after a crash: %s", round, warn);
        expect_integrity_ok(path);
        cache_db *c = cache_open(path, 1000000);
        cr_assert_not_null(c);
        char key[64], body[4000];
        for (size_t k = 0; k < nacked; k++) {
            snprintf(key, sizeof key, "crash-%d", acked[k]);
            expect_body(c, key, body, body_for(key, body, sizeof body));
        }
        long rows = cache_count(c);
        cr_assert(rows >= (long)nacked && rows <= (long)nacked + 3, "%ld rows, %zu acknowledged",
                  rows, nacked);
        cache_close(c);
    }
    free(acked);
}
