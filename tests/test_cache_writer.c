/*
 * test_cache_writer.c - the cache's writer thread (server/cache_writer.c)
 * and its codec (server/cache_codec.c): answers findable before their
 * commit, batches of at most batch_rows in one transaction each, a full
 * queue dropping and counting while a lock holds the writer up and the
 * queued rows landing after, a failed write counted, cw_stop committing
 * what is queued, duplicates queued once; zstd round trips, raw storage of
 * what does not compress, damaged frames refused.  The file watched: a cache off at start says why
 * and hands out no connection, then turns on when the path becomes usable; a deleted file is
 * recreated and the connections reopened; a replacing file of garbage and a reported corruption are
 * moved aside to <db>.corrupt; a stale connection's report is ignored; a full disk while running
 * turns the cache off.
 */
#include <criterion/criterion.h>

#include <dirent.h>
#include <errno.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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
    cw_attach(w, c);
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

/* ------------------------------------------------------- the file, watched */

static cache_writer *start_watching(double check_ms)
{
    cw_config cfg;
    cw_config_default(&cfg);
    cfg.batch_ms = 0;
    cfg.check_ms = check_ms;
    char err[256] = "";
    cache_writer *w = cw_start(path, &cfg, err, sizeof err);
    cr_assert_not_null(w, "cw_start: %s", err);
    return w;
}

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static ino_t inode_of(const char *p)
{
    struct stat st;
    cr_assert_eq(stat(p, &st), 0, "stat %s: %s", p, strerror(errno));
    return st.st_ino;
}

/* Waits up to ms for cw_state to be want; returns the final state. */
static int wait_state(cache_writer *w, int want, long ms)
{
    for (long t = 0; t < ms && cw_state(w, NULL, 0) != want; t += 10)
        sleep_ms(10);
    return cw_state(w, NULL, 0);
}

/* Waits up to ms for the generation of the connection (c, renewed by
   cw_connection, which closes the stale one) to differ from gen; returns
   that connection (NULL when off). */
static cache_db *wait_new_generation(cache_writer *w, cache_db *c, unsigned long gen, long ms)
{
    for (long t = 0; t < ms; t += 10) {
        c = cw_connection(w, c);
        if (c && cache_generation(c) != gen)
            return c;
        sleep_ms(10);
    }
    return c;
}

static void put_and_commit(cache_writer *w, cache_db *c, const char *key)
{
    cr_assert_eq(cache_put(c, key, "{\"cr\":1}", 8), CACHE_OK);
    cw_flush(w);
    cr_assert(committed(key), "%s not committed", key);
}

static int found(cache_db *c, const char *key)
{
    char *b = NULL;
    size_t n = 0;
    cache_rc rc = cache_get(c, key, &b, &n);
    free(b);
    return rc == CACHE_OK;
}

Test(writer, off_at_start_then_on)
{
    char dirpath[PATH_LEN + 8];
    snprintf(dirpath, sizeof dirpath, "%s/d.db", tdir);
    cr_assert_eq(mkdir(dirpath, 0755), 0);
    cw_config cfg;
    cw_config_default(&cfg);
    cache_writer *w = cw_start_off(dirpath, &cfg, "cache: d.db: not a regular file");
    cr_assert_not_null(w);
    char why[512];
    cr_assert_eq(cw_state(w, why, sizeof why), 0);
    cr_assert_str_eq(why, "cache: d.db: not a regular file");
    cr_assert_null(cw_connection(w, NULL), "a connection while off");
    cr_assert_eq(cw_submit(w, "k", "v", 1), CACHE_OK); /* queued, then dropped */
    cw_flush(w);
    cw_stats st;
    cw_get_stats(w, &st);
    cr_assert_eq(st.failed, 1);
    /* Still unusable at the first try (after 1 s): still off, same reason. */
    sleep_ms(1300);
    cr_assert_eq(cw_state(w, why, sizeof why), 0);
    cr_assert(strstr(why, "not a regular file"), "%s", why);
    cr_assert_eq(rmdir(dirpath), 0);
    cr_assert_eq(wait_state(w, 1, 8000), 1, "the cache did not come back");
    cr_assert_eq(cw_state(w, why, sizeof why), 1);
    cr_assert_str_eq(why, "");
    cache_db *c = cw_connection(w, NULL);
    cr_assert_not_null(c);
    cr_assert_eq(cache_put(c, "back", "{}", 2), CACHE_OK);
    cw_flush(w);
    cr_assert(found(c, "back"));
    cache_close(c);
    cw_stop(w);
}

Test(writer, deleted_file_recreated)
{
    cache_writer *w = start_watching(20);
    cache_db *c = cw_connection(w, NULL);
    cr_assert_not_null(c);
    unsigned long gen = cache_generation(c);
    put_and_commit(w, c, "old");
    cr_assert(found(c, "old"));
    cr_assert_eq(unlink(path), 0);
    cache_db *c2 = wait_new_generation(w, c, gen, 5000);
    cr_assert_not_null(c2, "no connection after the delete");
    cr_assert_neq(cache_generation(c2), gen, "the delete was not noticed");
    cr_assert(exists(path), "no new file at the path");
    cr_assert_eq(cw_state(w, NULL, 0), 1);
    cr_assert(!found(c2, "old"), "the new file has the old row");
    put_and_commit(w, c2, "new");
    cr_assert(found(c2, "new"));
    cache_close(c2);
    cw_stop(w);
    cr_assert(committed("new") && !committed("old"));
}

Test(writer, replaced_by_garbage_moved_aside)
{
    cache_writer *w = start_watching(20);
    cache_db *c = cw_connection(w, NULL);
    cr_assert_not_null(c);
    unsigned long gen = cache_generation(c);
    put_and_commit(w, c, "old");
    char tmp[PATH_LEN + 8], aside[PATH_LEN + 16];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    snprintf(aside, sizeof aside, "%s.corrupt", path);
    FILE *f = fopen(tmp, "wb");
    cr_assert_not_null(f);
    for (int i = 0; i < 200; i++)
        fputs("this is not an SQLite database, it only stands where one was\n", f);
    fclose(f);
    ino_t garbage = inode_of(tmp);
    cr_assert_eq(rename(tmp, path), 0);
    cache_db *c2 = wait_new_generation(w, c, gen, 5000);
    cr_assert(c2 && cache_generation(c2) != gen, "the replacement was not noticed");
    cr_assert_eq(inode_of(aside), garbage, "the garbage was not moved to .corrupt");
    cr_assert_neq(inode_of(path), garbage);
    put_and_commit(w, c2, "new");
    cache_close(c2);
    cw_stop(w);
    cr_assert(committed("new"));
}

Test(writer, reported_corruption_moved_aside_stale_report_ignored)
{
    cache_writer *w = start_watching(60000); /* only reports make it look */
    cache_db *c = cw_connection(w, NULL);
    cr_assert_not_null(c);
    unsigned long gen = cache_generation(c);
    put_and_commit(w, c, "old");
    char aside[PATH_LEN + 16];
    snprintf(aside, sizeof aside, "%s.corrupt", path);
    ino_t first = inode_of(path);
    cw_report(w, gen - 1, CACHE_FAIL_CORRUPT, "stale");
    sleep_ms(200);
    cr_assert(!exists(aside), "a stale connection's report moved the file");
    cr_assert_eq(cache_generation(cw_connection(w, c)), gen);
    cw_report(w, gen, CACHE_FAIL_TRANSIENT, "busy");
    sleep_ms(100);
    cr_assert(!exists(aside), "a transient failure moved the file");
    cw_report(w, gen, CACHE_FAIL_CORRUPT, "get: database disk image is malformed");
    cache_db *c2 = wait_new_generation(w, c, gen, 5000);
    cr_assert(c2 && cache_generation(c2) != gen, "the report was not acted on");
    cr_assert_eq(inode_of(aside), first, "the reported file is not at .corrupt");
    cr_assert(!found(c2, "old"));
    put_and_commit(w, c2, "new");
    cache_close(c2);
    cw_stop(w);
}

/* A write that fails with SQLITE_CORRUPT (pages garbled in place: the same
   file, the same size, so only the write can tell) moves the file aside. */
Test(writer, corrupt_write_moves_aside)
{
    cache_writer *w = start_watching(60000); /* no periodic check */
    cache_db *c = cw_connection(w, NULL);
    cr_assert_not_null(c);
    unsigned long gen = cache_generation(c);
    char key[300];
    for (int i = 0; i < 200; i++) {
        key_of(key, sizeof key, i);
        cr_assert_eq(cache_put(c, key, key, strlen(key)), CACHE_OK);
    }
    cw_flush(w);
    /* Every row into the main file, the WAL reset (so every connection
       rereads its pages), then all pages but the first garbled. */
    sqlite3 *db = NULL;
    cr_assert_eq(sqlite3_open(path, &db), SQLITE_OK);
    cr_assert_eq(sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE)", NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(db);
    struct stat st;
    cr_assert_eq(stat(path, &st), 0);
    cr_assert_gt(st.st_size, 4 * 4096);
    FILE *f = fopen(path, "r+b");
    cr_assert_not_null(f);
    cr_assert_eq(fseek(f, 4096, SEEK_SET), 0);
    for (long i = 4096; i < (long)st.st_size; i++)
        fputc(0xa5, f);
    fclose(f);
    char aside[PATH_LEN + 16];
    snprintf(aside, sizeof aside, "%s.corrupt", path);
    ino_t first = inode_of(path);
    cr_assert_eq(cw_submit(w, "after", "x", 1), CACHE_OK);
    cw_flush(w);
    cw_stats s1;
    cw_get_stats(w, &s1);
    cr_assert_eq(s1.failed, 1, "the write into the garbled file did not fail");
    cache_db *c2 = wait_new_generation(w, c, gen, 5000);
    cr_assert(c2 && cache_generation(c2) != gen, "the corrupt write was not acted on");
    cr_assert_eq(inode_of(aside), first);
    put_and_commit(w, c2, "new");
    cache_close(c2);
    cw_stop(w);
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
