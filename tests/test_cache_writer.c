/*
 * test_cache_writer.c - the cache's writer thread (server/cache_writer.c)
 * and its codec (server/cache_codec.c): answers findable before their
 * commit, batches of at most batch_rows in one transaction each, a full
 * queue dropping and counting while a lock holds the writer up and the
 * queued rows landing after, a failed write counted, cw_stop committing
 * what is queued, duplicates queued once; zstd round trips, raw storage of
 * what does not compress, damaged frames refused.
 */
#include <criterion/criterion.h>

#include <dirent.h>
#include <errno.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cache.h"
#include "cache_codec.h"
#include "cache_writer.h"

#define PATH_LEN 512

static char tdir[256];
static char path[PATH_LEN];

static void setup(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(tdir, sizeof tdir, "%s/colimpact-writer-XXXXXX", base && *base ? base : "/tmp");
    cr_assert_not_null(mkdtemp(tdir), "mkdtemp: %s", strerror(errno));
    snprintf(path, sizeof path, "%s/w.db", tdir);
    int rebuilt;
    char warn[512];
    cr_assert_eq(cache_prepare(path, &rebuilt, warn, sizeof warn), 0, "%s", warn);
}

static void teardown(void)
{
    DIR *d = opendir(tdir);
    if (d) {
        struct dirent *e;
        char p[PATH_LEN + 256];
        while ((e = readdir(d)) != NULL)
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
                snprintf(p, sizeof p, "%s/%s", tdir, e->d_name);
                unlink(p);
            }
        closedir(d);
    }
    rmdir(tdir);
}

TestSuite(writer, .init = setup, .fini = teardown, .timeout = 60);

static cache_writer *start(size_t queue_rows, size_t batch_rows, double batch_ms)
{
    cw_config cfg;
    cw_config_default(&cfg);
    cfg.queue_rows = queue_rows;
    cfg.batch_rows = batch_rows;
    cfg.batch_ms = batch_ms;
    char err[256] = "";
    cache_writer *w = cw_start(path, &cfg, err, sizeof err);
    cr_assert_not_null(w, "cw_start: %s", err);
    return w;
}

/* Does a plain connection (no writer: SQLite only) have key? */
static int committed(const char *key)
{
    cache_db *c = cache_open(path, 100000);
    cr_assert_not_null(c);
    char *b = NULL;
    size_t n = 0;
    cache_rc rc = cache_get(c, key, &b, &n);
    cr_assert(rc == CACHE_OK || rc == CACHE_MISS, "%s", cache_last_error(c));
    free(b);
    cache_close(c);
    return rc == CACHE_OK;
}

static long rows(void)
{
    cache_db *c = cache_open(path, 100000);
    cr_assert_not_null(c);
    long n = cache_count(c);
    cache_close(c);
    return n;
}

static void key_of(char *buf, size_t len, int i)
{
    snprintf(buf, len, "{\"key\":%d,\"pad\":\"%0200d\"}", i, i);
}

/* A connection given the writer finds its own put at once, before the
   commit (held off by a long batch_ms); SQLite has it only after. */
Test(writer, found_before_commit)
{
    cache_writer *w = start(16, 256, 60000);
    cache_db *c = cache_open(path, 1000);
    cr_assert_not_null(c);
    cache_use_writer(c, w);
    const char *body = "{\"cr\":0.5,\"cached\":false}";
    cr_assert_eq(cache_put(c, "k1", body, strlen(body)), CACHE_OK);
    char *got = NULL;
    size_t n = 0;
    cr_assert_eq(cache_get(c, "k1", &got, &n), CACHE_OK);
    cr_assert_eq(n, strlen(body));
    cr_assert_str_eq(got, body);
    free(got);
    cr_assert_eq(cache_get(c, "k2", &got, &n), CACHE_MISS);
    cr_assert(!committed("k1"), "committed although batch_ms had not passed");
    cw_stats st;
    cw_get_stats(w, &st);
    cr_assert_eq(st.queued, 1);
    cache_close(c);
    cw_stop(w); /* drains: the row lands */
    cr_assert(committed("k1"));
}

/* cw_stop commits everything queued, however long batch_ms. */
Test(writer, stop_drains_the_queue)
{
    cache_writer *w = start(1000, 256, 60000);
    char key[256];
    for (int i = 0; i < 300; i++) {
        key_of(key, sizeof key, i);
        cr_assert_eq(cw_submit(w, key, key, strlen(key)), CACHE_OK);
    }
    cr_assert_eq(rows(), 0, "rows committed before batch_ms or a full batch");
    cw_stop(w);
    cr_assert_eq(rows(), 300);
}

/* At most batch_rows per transaction; a burst goes in few transactions. */
Test(writer, batches)
{
    cache_writer *w = start(1000, 100, 200);
    char key[256];
    for (int i = 0; i < 450; i++) {
        key_of(key, sizeof key, i);
        cr_assert_eq(cw_submit(w, key, key, strlen(key)), CACHE_OK);
    }
    cw_flush(w);
    cw_stats st;
    cw_get_stats(w, &st);
    cr_assert_eq(st.committed, 450);
    cr_assert_eq(st.failed, 0);
    cr_assert_eq(st.queued, 0);
    /* 5 is the least (100 rows each); the submits take well under the
       200 ms a partial batch waits, so a few more would be a slow machine. */
    cr_assert(st.batches >= 5 && st.batches <= 10, "%llu transactions for 450 rows", st.batches);
    cr_assert_eq(rows(), 450);
    cw_stop(w);
}

/* The same key queued twice is queued once. */
Test(writer, duplicate_queued_once)
{
    cache_writer *w = start(8, 256, 60000);
    cr_assert_eq(cw_submit(w, "same", "a", 1), CACHE_OK);
    cr_assert_eq(cw_submit(w, "same", "a", 1), CACHE_OK);
    cw_stats st;
    cw_get_stats(w, &st);
    cr_assert_eq(st.accepted, 1);
    cr_assert_eq(st.queued, 1);
    cw_stop(w);
    cr_assert_eq(rows(), 1);
}

/* Another connection holds the write lock: the writer cannot commit, its
   queue of 4 fills, the rest is dropped and counted, every put returns at
   once; released, the 4 land and the dropped ones do not. */
Test(writer, full_queue_drops_while_held_up)
{
    sqlite3 *holder = NULL;
    cr_assert_eq(sqlite3_open(path, &holder), SQLITE_OK);
    cr_assert_eq(sqlite3_exec(holder, "BEGIN IMMEDIATE", NULL, NULL, NULL), SQLITE_OK);

    cache_writer *w = start(4, 256, 1);
    char key[256];
    int ok = 0, dropped = 0;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (int i = 0; i < 10; i++) {
        key_of(key, sizeof key, i);
        cache_rc rc = cw_submit(w, key, key, strlen(key));
        cr_assert(rc == CACHE_OK || rc == CACHE_DROPPED);
        if (rc == CACHE_OK)
            ok++;
        else
            dropped++;
        /* A moment for the writer to take the first batch and block on the
           lock: the queue bound must include the batch being committed. */
        if (i == 0) {
            struct timespec pause = {0, 20 * 1000 * 1000};
            nanosleep(&pause, NULL);
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ms = (double)(t1.tv_sec - t0.tv_sec) * 1e3 + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-6;
    cr_assert(ms < 1000, "the puts waited %.0f ms for the held-up writer", ms);
    cr_assert_eq(ok, 4);
    cr_assert_eq(dropped, 6);
    cw_stats st;
    cw_get_stats(w, &st);
    cr_assert_eq(st.dropped, 6);
    cr_assert_eq(st.accepted, 4);
    cr_assert_eq(st.committed, 0);
    /* Queued rows are found while held up; dropped ones are not. */
    char *b = NULL;
    size_t n = 0;
    key_of(key, sizeof key, 3);
    cr_assert_eq(cw_find(w, key, &b, &n), CACHE_OK);
    free(b);
    key_of(key, sizeof key, 4);
    cr_assert_eq(cw_find(w, key, &b, &n), CACHE_MISS);

    cr_assert_eq(sqlite3_exec(holder, "COMMIT", NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(holder);
    cw_flush(w);
    cw_get_stats(w, &st);
    cr_assert_eq(st.committed, 4);
    cr_assert_eq(st.failed, 0);
    for (int i = 0; i < 10; i++) {
        key_of(key, sizeof key, i);
        cr_assert_eq(committed(key), i < 4, "row %d", i);
    }
    /* Room again: a new put is accepted. */
    cr_assert_eq(cw_submit(w, "after", "x", 1), CACHE_OK);
    cw_stop(w);
    cr_assert(committed("after"));
}

/* A write that fails loses its rows, counted; the writer goes on. */
Test(writer, failed_write_counted)
{
    cache_writer *w = start(16, 256, 0);
    sqlite3 *db = NULL;
    cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
    cr_assert_eq(sqlite3_exec(db, "ALTER TABLE results RENAME TO gone", NULL, NULL, NULL),
                 SQLITE_OK);
    cr_assert_eq(cw_submit(w, "lost", "x", 1), CACHE_OK);
    cw_flush(w);
    cw_stats st;
    cw_get_stats(w, &st);
    cr_assert_eq(st.failed, 1);
    cr_assert_eq(st.committed, 0);
    cr_assert_eq(st.queued, 0);
    cr_assert_eq(sqlite3_exec(db, "ALTER TABLE gone RENAME TO results", NULL, NULL, NULL),
                 SQLITE_OK);
    sqlite3_close(db);
    cr_assert_eq(cw_submit(w, "kept", "y", 1), CACHE_OK);
    cw_flush(w);
    cw_get_stats(w, &st);
    cr_assert_eq(st.committed, 1);
    cw_stop(w);
    cr_assert(committed("kept") && !committed("lost"));
}

/* ------------------------------------------------------------------ codec */

Test(writer, codec_round_trips)
{
    cc_codec *cc = cc_new();
    cr_assert_not_null(cc);
    static char json[50000];
    size_t len = 0;
    for (int i = 0; len + 40 < sizeof json; i++)
        len += (size_t)snprintf(json + len, sizeof json - len, "{\"tau\":%d.25,\"w\":0.%06d},", i,
                                (i * 7919) % 1000000);
    int enc = -1;
    void *frame = NULL;
    size_t flen = 0;
    cr_assert_eq(cc_encode(cc, json, len, &enc, &frame, &flen), 0);
    cr_assert_eq(enc, CC_ZSTD);
    cr_assert(flen < len / 2, "%zu -> %zu bytes", len, flen);
    char *back = NULL;
    size_t blen = 0;
    cr_assert_eq(cc_decode(cc, enc, frame, flen, &back, &blen), 0);
    cr_assert_eq(blen, len);
    cr_assert(memcmp(back, json, len) == 0 && back[len] == '\0');
    free(back);

    /* Damaged: truncated, or a byte of the payload changed. */
    cr_assert_eq(cc_decode(cc, CC_ZSTD, frame, flen / 2, &back, &blen), -1);
    cr_assert_null(back);
    ((unsigned char *)frame)[flen / 2] ^= 0x5a;
    if (cc_decode(cc, CC_ZSTD, frame, flen, &back, &blen) == 0) {
        /* zstd's block checks do not catch every flipped byte: then the
           bytes must at least differ, never be passed off as the body. */
        cr_assert(blen != len || memcmp(back, json, len) != 0);
        free(back);
    }
    free(frame);
    cr_assert_eq(cc_decode(cc, 7, "x", 1, &back, &blen), -1, "unknown encoding accepted");

    /* Incompressible bytes and tiny bodies are stored raw. */
    static char noise[4096];
    unsigned h = 12345;
    for (size_t i = 0; i < sizeof noise; i++) {
        h = h * 1103515245u + 12345u;
        noise[i] = (char)(h >> 16);
    }
    cr_assert_eq(cc_encode(cc, noise, sizeof noise, &enc, &frame, &flen), 0);
    cr_assert_eq(enc, CC_RAW);
    cr_assert_null(frame);
    cr_assert_eq(cc_encode(cc, "{}", 2, &enc, &frame, &flen), 0);
    cr_assert_eq(enc, CC_RAW);
    cr_assert_eq(cc_decode(cc, CC_RAW, "{}", 2, &back, &blen), 0);
    cr_assert_str_eq(back, "{}");
    free(back);
    cc_free(cc);
}
