/*
 * cache.h - the SQLite result cache of the HTTP service.
 *
 * One database file, WAL mode, synchronous=NORMAL (survives a crash of the
 * process; a power cut may lose the last commits, which a cache can afford),
 * a busy timeout, and one connection per worker thread with persistent
 * prepared statements.  Keys are the canonical request texts of the handler
 * (hd_canonical_request: they carry the service, model and answer versions,
 * so a new model version or answer shape misses); values are response bodies, stored compressed
 * (cache_codec.h) and given back as produced.
 *
 * The table is bounded in rows and, optionally, in stored bytes (key plus
 * stored body, page overhead not counted): past either bound the oldest rows
 * are evicted.  The bounds hold after every write transaction.
 *
 * Writes: cache_put on a plain connection commits before it returns.  In the
 * server every connection is given the shared writer (cache_use_sink):
 * then cache_put only queues a copy for the writer thread, which commits in
 * batches (cache_writer.h), and cache_get looks at the queued answers first,
 * so an answer is found from the moment its put returns.
 *
 * No function here aborts or crashes on a bad database: it reports and the
 * caller answers without the cache.
 */
#ifndef COLIMPACT_CACHE_H
#define COLIMPACT_CACHE_H

#include <stddef.h>

typedef struct cache_db cache_db;

typedef enum {
    CACHE_OK = 0, /* found (get) / stored, or queued with a writer (put) */
    CACHE_MISS,   /* get: no such key */
    CACHE_ERR,    /* SQLite failed: the message is in cache_last_error() */
    CACHE_DROPPED /* put with a writer: its queue was full, nothing stored */
} cache_rc;

/* One row of cache_put_batch: key (NUL-terminated) -> body[0..len). */
typedef struct {
    const char *key;
    const char *body;
    size_t len;
} cache_item;

/* At start, before any cache_open: create the file and its schema, or check
 * an existing one (PRAGMA integrity_check).  A file of schema version 1 is
 * upgraded in place (one transaction; its rows are kept and still hit, their
 * bodies stay uncompressed until they are replaced or evicted).  A file that
 * is not a database, is corrupt or has a foreign schema is moved aside to
 * "<path>.corrupt" (with its -wal and -shm) and a new one is created; then
 * *rebuilt = 1 and a one-line warning is written to warn.  Returns 0, or -1
 * when no usable database can be made at path (warn says why). */
int cache_prepare(const char *path, int *rebuilt, char *warn, size_t warnlen);

/* A connection for the calling thread (not to be shared between threads at
 * once; it may be handed to another thread).  max_rows bounds the table
 * (> 0); no byte bound until cache_limit_bytes.  NULL on failure. */
cache_db *cache_open(const char *path, long max_rows);

/* Bounds the stored bytes (keys plus stored bodies) in the writes of this
 * connection: past max_bytes the oldest rows are evicted down to 90% of it.
 * 0 (the default): no byte bound. */
void cache_limit_bytes(cache_db *db, long long max_bytes);

/* Where a connection's writes go instead of its own transactions: the
 * server's writer thread (cache_writer.h) gives every connection one.  The
 * connection does not know who implements it, so the SQLite layer does not
 * depend on the writer that uses it. */
typedef struct {
    /* Queue a copy of key -> body: CACHE_OK, or CACHE_DROPPED when full. */
    cache_rc (*submit)(void *ctx, const char *key, const char *body, size_t len);
    /* A queued answer for key (CACHE_OK with a malloc'd copy), else CACHE_MISS. */
    cache_rc (*find)(void *ctx, const char *key, char **body, size_t *len);
    /* A lookup failed for a reason that is about the file (cache_failure_of). */
    void (*report)(void *ctx, unsigned long gen, int failure, const char *why);
} cache_sink;

/* From now on cache_put goes to sink and cache_get asks its find first.
 * sink and ctx are not owned: they must outlive the connection (cache_close
 * it first). */
void cache_use_sink(cache_db *db, const cache_sink *sink, void *ctx);

/* Look key up (the writer's queue first, when there is one).  On CACHE_OK
 * *body is a malloc'd copy (caller frees) of *len bytes, NUL-terminated.
 * CACHE_ERR also when a stored row cannot be decoded. */
cache_rc cache_get(cache_db *db, const char *key, char **body, size_t *len);

/* Store (or replace) key -> body.  Without a writer: one immediate
 * transaction, with eviction, committed on return.  With a writer: a copy
 * is queued (CACHE_OK) or, the queue being full, dropped (CACHE_DROPPED);
 * it never waits for SQLite.  The caller keeps key and body. */
cache_rc cache_put(cache_db *db, const char *key, const char *body, size_t len);

/* Stores n rows in one immediate transaction (bodies compressed first,
 * outside the lock), then evicts by rows and by bytes; all or nothing.
 * Never goes through a writer (it is what the writer calls). */
cache_rc cache_put_batch(cache_db *db, const cache_item *items, size_t n);

/* Rows in the table (-1 on error). */
long cache_count(cache_db *db);

/* Stored bytes of the table as the last committed write left them (keys
 * plus stored bodies; -1 on error). */
long long cache_stored_bytes(cache_db *db);

/* What the last committed cache_put_batch of this connection did: the rows
   it added (new rows less evicted ones; a replaced row adds none) and the
   stored bytes it left (-1 before any commit).  For gauges that must not
   count the table (cache_count scans it). */
void cache_put_totals(const cache_db *c, long long *rows_added, long long *stored_bytes);

/* The last SQLite error message of this connection. */
const char *cache_last_error(const cache_db *db);

/* Finalize the statements and close (safe on NULL).  Does not stop a writer
 * given with cache_use_sink. */
void cache_close(cache_db *db);

/* ---- While running (the writer uses these: cache_writer.h) ---- */

/* What the last failure of a connection says about its file. */
typedef enum {
    CACHE_FAIL_TRANSIENT = 0, /* none, busy, out of memory, ...: try again later */
    CACHE_FAIL_CORRUPT,       /* SQLITE_CORRUPT or SQLITE_NOTADB: the file is damaged */
    CACHE_FAIL_MOVED,         /* SQLITE_READONLY_DBMOVED: the file was deleted or renamed */
    CACHE_FAIL_UNUSABLE       /* full disk, read-only, I/O error, permissions */
} cache_failure;

cache_failure cache_failure_of(const cache_db *db);

/* The writer's generation of the file a connection was opened on (0 by
 * default).  With a sink, cache_get reports its non-transient failures to
 * it (its report) with this generation, so that a stale connection's report
 * about a file already replaced is ignored. */
void cache_set_generation(cache_db *db, unsigned long gen);
unsigned long cache_generation(const cache_db *db);

/* cache_close for a connection whose file was deleted, replaced or moved
 * aside: no checkpoint on close, so the -wal at the path (which may be a new
 * file's by now) is neither written nor deleted. */
void cache_close_moved(cache_db *db);

/* After the file at path was found deleted, replaced (corrupt = 0) or
 * corrupt or truncated (corrupt = 1) while running, with the connections to
 * the old file closed or about to be closed with cache_close_moved:
 * corrupt: the file and its -wal, -shm are moved aside to "<path>.corrupt"
 * and a new database is created (*rebuilt = 1); otherwise the -wal and -shm
 * left at path (the old file's) are removed and cache_prepare runs on what is
 * at path now (a new database when there is none; a file that is not one of
 * ours is moved aside).  0, or -1 with warn saying why. */
int cache_recover(const char *path, int corrupt, int *rebuilt, char *warn, size_t warnlen);

#endif
