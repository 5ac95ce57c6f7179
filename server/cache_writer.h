/*
 * cache_writer.h - the cache's writer thread: request threads hand it
 * finished answers and go on; it commits them in batches.
 *
 * One writer per database file, with its own connection (cache.h).  A put
 * copies key and body into a bounded queue (cw_submit) and returns at once:
 * it never waits for SQLite, a commit or the writer.  The writer takes up to
 * batch_rows queued answers, waiting at most batch_ms after the oldest of
 * them for more, compresses and commits them in one transaction (with the
 * eviction: cache_put_batch), and starts again.
 *
 * An answer stays in the queue until its transaction has committed (or
 * failed), so cw_find, which cache_get asks first, finds it from the moment
 * cw_submit returned until SQLite has it.  queue_rows counts those in the
 * batch being committed: it bounds what a kill -9 can lose.
 *
 * A full queue drops the answer (it was already served): counted, and a
 * line on stderr at the start of each burst of drops (at most one a second)
 * with the running count.  A failed batch is counted and logged likewise;
 * its rows are lost, never retried.  cw_stop commits everything queued
 * before it returns (SIGTERM drains the queue).
 *
 * The file, watched.  The writer owns the cache's state, on or off, and the
 * file's generation.  Every check_ms (and at once after a report) it stats
 * the path: a file deleted, replaced (another device or inode) or truncated
 * (smaller than it was: SQLite never shrinks it here) is noticed, a new
 * database made (cache_recover: a truncated file is moved aside to
 * <path>.corrupt, a replacing file is checked like one found at start) and
 * the generation bumped, so that every worker's connection is reopened on
 * its next request (cw_connection).  A get or a batch failing with
 * SQLITE_CORRUPT / SQLITE_NOTADB moves the file aside and starts a new one
 * likewise.  A failure that makes the file unusable (full disk, read-only,
 * I/O error, permissions), or no usable database at all, turns the cache
 * off: one warning line on stderr, cw_state says why, cw_connection hands
 * out no connection, queued answers are dropped.  While off the writer tries
 * again (cache_prepare, then its connection), after 1 s, then waits twice
 * as long each time up to CW_RETRY_MAX_MS; when a try succeeds the cache is
 * on again (one line on stderr).
 *
 * Thread-safe: any number of threads may submit and find at once.
 */
#ifndef COLIMPACT_CACHE_WRITER_H
#define COLIMPACT_CACHE_WRITER_H

#include <stddef.h>

#include "cache.h"

#define CW_QUEUE_ROWS   1024                   /* default queue_rows */
#define CW_QUEUE_BYTES  (128u * 1024u * 1024u) /* default queue_bytes */
#define CW_BATCH_ROWS   256                    /* default batch_rows */
#define CW_BATCH_MS     2.0                    /* default batch_ms */
#define CW_CHECK_MS     1000.0                 /* default check_ms */
#define CW_RETRY_MAX_MS 16000.0                /* longest wait between two tries to turn back on */

typedef struct cache_writer cache_writer;

typedef struct {
    long max_rows;       /* the table's row bound (> 0, as cache_open) */
    long long max_bytes; /* the table's byte bound (cache_limit_bytes; 0: none) */
    size_t queue_rows;   /* answers accepted and not yet committed, at most (0: default) */
    size_t queue_bytes;  /* their keys and bodies, bytes at most (0: default) */
    size_t batch_rows;   /* rows per transaction, at most (0: default) */
    double batch_ms;     /* wait for a fuller batch, ms after the oldest queued (< 0: default) */
    double check_ms;     /* the file is checked every check_ms (<= 0: default) */
} cw_config;

/* Counters since cw_start. */
typedef struct {
    unsigned long long accepted;  /* puts queued */
    unsigned long long committed; /* rows committed */
    unsigned long long dropped;   /* puts refused: queue full */
    unsigned long long failed;    /* rows of failed transactions */
    unsigned long long batches;   /* transactions attempted */
    size_t queued;                /* accepted, not yet committed or failed, now */
    long long rows;               /* rows in the table: counted when the writer opens the
                                     file, then kept by its commits (another process's
                                     writes show at the next open); -1: unknown or off */
    long long bytes;              /* stored bytes as its last commit left them; -1: unknown */
} cw_stats;

/* The defaults above, with max_rows 100000 and no byte bound. */
void cw_config_default(cw_config *cfg);

/* Opens the writer's connection to path (cache_prepare done) and starts its
   thread.  NULL on failure, with err (may be NULL) saying why. */
cache_writer *cw_start(const char *path, const cw_config *cfg, char *err, size_t errlen);

/* A writer whose cache is off from the start (there is no usable database
   at path: reason, e.g. cache_prepare's warning), trying to turn it on as
   described above.  NULL only when out of memory or no thread. */
cache_writer *cw_start_off(const char *path, const cw_config *cfg, const char *reason);

/* 1 when the cache is on; 0 when off, with the reason copied to reason
   (may be NULL). */
int cw_state(cache_writer *w, char *reason, size_t len);

/* The calling thread's connection for the current file: cur when it is of
   the current generation; otherwise cur is closed (cache_close_moved) and a
   new connection opened, given w (cache_use_writer) and tagged with the
   generation; NULL when the cache is off or the file cannot be opened now.
   Two atomic loads when cur is current. */
cache_db *cw_connection(cache_writer *w, cache_db *cur);

/* From now on c's puts go to w's queue and its lookups look there first
   (cache.h cache_use_sink).  w must outlive c. */
void cw_attach(cache_writer *w, cache_db *c);

/* A connection of generation gen failed with f (cache_failure_of), why:
   the writer checks the file at once; a corruption of the current file moves
   it aside.  Ignored for another generation.  Never blocks on I/O. */
void cw_report(cache_writer *w, unsigned long gen, cache_failure f, const char *why);

/* Queues a copy of key -> body[0..len): CACHE_OK (also when key is already
   queued: the queued answer stands), or CACHE_DROPPED when the queue is
   full, the writer is stopping or the copy cannot be allocated.  Never
   blocks on I/O; the caller keeps key and body. */
cache_rc cw_submit(cache_writer *w, const char *key, const char *body, size_t len);

/* The queued answer for key: CACHE_OK with *body a malloc'd NUL-terminated
   copy of *len bytes (caller frees), or CACHE_MISS (not queued, or no
   memory for the copy).  Costs one atomic load when the queue is empty. */
cache_rc cw_find(cache_writer *w, const char *key, char **body, size_t *len);

/* Waits until every answer queued before the call is committed or failed
   (for tests and tools; under steady load it waits for the queue to empty). */
void cw_flush(cache_writer *w);

void cw_get_stats(cache_writer *w, cw_stats *out);

/* Commits everything queued, stops the thread, logs the counters when
   anything was dropped or failed, closes and frees (safe on NULL).  Every
   connection given w with cache_use_writer must be closed before. */
void cw_stop(cache_writer *w);

#endif
