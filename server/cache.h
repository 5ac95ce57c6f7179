/*
 * cache.h - the SQLite result cache of the HTTP service.
 *
 * One database file, WAL mode, synchronous=NORMAL (survives a crash of the
 * process; a power cut may lose the last commits, which a cache can afford),
 * a busy timeout, and one connection per worker thread with persistent
 * prepared statements.  Keys are the canonical request texts of the handler
 * (hd_canonical_request: they carry the service and model versions, so a new
 * model version misses); values are response bodies, stored as produced.
 * The number of rows is bounded: past the bound the oldest rows are evicted.
 * No function here aborts or crashes on a bad database: it reports and the
 * caller answers without the cache.
 */
#ifndef COLIMPACT_CACHE_H
#define COLIMPACT_CACHE_H

#include <stddef.h>

typedef struct cache_db cache_db;

typedef enum {
    CACHE_OK = 0, /* found (get) / stored (put) */
    CACHE_MISS,   /* get: no such key */
    CACHE_ERR     /* SQLite failed: the message is in cache_last_error() */
} cache_rc;

/* At start, before any cache_open: create the file and its schema, or check
 * an existing one (PRAGMA integrity_check).  A file that is not a database,
 * is corrupt or has a foreign schema is moved aside to "<path>.corrupt" (with
 * its -wal and -shm) and a new one is created; then *rebuilt = 1 and a
 * one-line warning is written to warn.  Returns 0, or -1 when no usable
 * database can be made at path (warn says why). */
int cache_prepare(const char *path, int *rebuilt, char *warn, size_t warnlen);

/* A connection for the calling thread (not to be shared between threads).
 * max_rows bounds the table (> 0).  NULL on failure. */
cache_db *cache_open(const char *path, long max_rows);

/* Look key up.  On CACHE_OK *body is a malloc'd copy (caller frees) of
 * *len bytes, NUL-terminated. */
cache_rc cache_get(cache_db *db, const char *key, char **body, size_t *len);

/* Store (or replace) key -> body in one immediate transaction; evicts the
 * oldest rows when the table exceeds max_rows. */
cache_rc cache_put(cache_db *db, const char *key, const char *body, size_t len);

/* Rows in the table (-1 on error). */
long cache_count(cache_db *db);

/* The last SQLite error message of this connection. */
const char *cache_last_error(const cache_db *db);

/* Finalize the statements and close (safe on NULL). */
void cache_close(cache_db *db);

#endif
