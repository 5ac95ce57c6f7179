/*
 * cache.c - the SQLite result cache (see cache.h).
 *
 * Schema (version CACHE_SCHEMA_VERSION):
 *   results(id INTEGER PRIMARY KEY, created INTEGER NOT NULL, size INTEGER NOT NULL,
 *           enc INTEGER NOT NULL, key TEXT NOT NULL UNIQUE, body BLOB NOT NULL)
 *   meta(name TEXT PRIMARY KEY, value TEXT NOT NULL)
 *     'schema_version' -> '2'
 *     'stored_bytes'   -> sum(size): kept in step by every write transaction
 *                         and recomputed by cache_prepare
 * size is the bytes of key plus stored body; enc says how body is stored
 * (cache_codec.h: 0 raw, 1 zstd).  The small columns come before key and
 * body so that reading id and size, as eviction by bytes does, stays on the
 * table's leaf pages (a column after a long body would be read through its
 * overflow chain).
 *
 * Version 1 was results(id, key, body, created) with raw bodies: it is
 * upgraded in place by cache_prepare (renamed, copied into the new table
 * with enc 0, dropped), so its rows still hit.
 *
 * A put is INSERT OR REPLACE: a new or replaced key gets a fresh id, larger than
 * every id in the table (SQLite's rowid is max(rowid) + 1), so ids are the
 * insertion order and the oldest rows are the lowest ids.
 *
 * Eviction by rows costs one O(log n) lookup per transaction: with new = the
 * id just inserted and old = min(id), the table holds at most new - old + 1
 * rows (the ids are distinct).  When that bound exceeds max_rows, every row
 * with id <= new - keep is deleted (keep = 90% of max_rows), a batch of about
 * 10% of the rows.  The bound is computed from the shared table inside the
 * write lock, so it holds across any number of connections and processes.
 * Replacements leave gaps in the ids; the bound then overestimates the rows
 * and an eviction may leave fewer than 90% of max_rows, never more than
 * max_rows: what is kept is always the newest rows.
 *
 * Eviction by bytes: the transaction reads stored_bytes, adds what it
 * inserts, subtracts what it replaces and evicts, and writes it back, all
 * under the write lock (so it is exact for every writer of the file, all of
 * which are this code).  When it exceeds max_bytes, the oldest rows are
 * deleted until it is at most 90% of max_bytes.  So after every commit the
 * stored bytes are within the bound; the file is larger by SQLite's page
 * overhead, the key index and the WAL.
 *
 * Corruption is detected at cache_prepare: a file SQLite refuses
 * (SQLITE_NOTADB, SQLITE_CORRUPT), a schema that is not exactly ours (the
 * stored CREATE texts and the meta version), or PRAGMA integrity_check not
 * "ok".  Only those move the file aside; any other failure (busy, I/O,
 * permissions, read-only) leaves it alone and returns -1, so that a healthy
 * cache is never thrown away for a transient reason.
 *
 * While running, corruption is what a lookup or a write reports as
 * SQLITE_CORRUPT / SQLITE_NOTADB (cache_failure_of); the connection tells
 * its writer, which moves the file aside with cache_recover (as at start).
 *
 * No global mutable state; one cache_db per thread.
 */
#include "cache.h"

#include "cache_codec.h"
#include "clock.h"

#include <errno.h>
#include <sqlite3.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define CACHE_SCHEMA_VERSION "2"
#define CACHE_BUSY_MS        5000
#define CACHE_ERR_LEN        512

#define RESULTS_DEF                                                                                \
    "results(id INTEGER PRIMARY KEY, created INTEGER NOT NULL, size INTEGER NOT NULL, "            \
    "enc INTEGER NOT NULL, key TEXT NOT NULL UNIQUE, body BLOB NOT NULL)"
#define RESULTS_DEF_V1                                                                             \
    "results(id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, body BLOB NOT NULL, "               \
    "created INTEGER NOT NULL)"
/* sum(size), or stored_bytes when present (cache_prepare keeps it present). */
#define STORED_BYTES_SQL                                                                           \
    "SELECT coalesce((SELECT CAST(value AS INTEGER) FROM meta WHERE name = 'stored_bytes'), "      \
    "(SELECT coalesce(sum(size), 0) FROM results))"
#define SET_STORED_BYTES_SQL "INSERT OR REPLACE INTO meta(name, value) VALUES ('stored_bytes', ?1)"
#define META_DEF             "meta(name TEXT PRIMARY KEY, value TEXT NOT NULL)"

struct cache_db {
    sqlite3 *db;
    sqlite3_stmt *get, *put, *old_size, *oldest, *count, *sum_upto, *evict, *scan, *get_bytes,
        *set_bytes, *begin, *commit, *rollback;
    long max_rows;
    long keep;              /* rows left after an eviction */
    long long max_bytes;    /* 0: no byte bound */
    cc_codec *codec;        /* this connection's zstd contexts */
    const cache_sink *sink; /* not owned; NULL: puts commit synchronously */
    void *sink_ctx;
    unsigned long gen;   /* the file generation it was opened on (cache_set_generation) */
    long long put_rows;  /* the last cache_put_batch: rows added (new minus evicted) */
    long long put_bytes; /* and the stored bytes it left (-1: none committed yet) */
    int code;            /* extended SQLite code of the last failure (0: none or not SQLite) */
    char err[CACHE_ERR_LEN];
};

/* ---------------------------------------------------------------- helpers */

static void put_str(char *buf, size_t len, const char *s)
{
    if (buf && len > 0)
        snprintf(buf, len, "%s", s);
}

/* printf into warn (when there is room), flattened to one line. */
static void one_line(char *s);
__attribute__((format(printf, 3, 4))) static void warnf(char *warn, size_t len, const char *fmt,
                                                        ...)
{
    if (!warn || len == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(warn, len, fmt, ap);
    va_end(ap);
    one_line(warn);
}

/* Replaces control characters (newlines in SQLite messages) by spaces. */
static void one_line(char *s)
{
    for (; s && *s; s++)
        if ((unsigned char)*s < 0x20)
            *s = ' ';
}

/* "<SQLite message> (<OS error>)" when SQLite saw an OS error. */
static void sqlite_reason(sqlite3 *db, char *buf, size_t len)
{
    int sys = db ? sqlite3_system_errno(db) : 0;
    const char *msg = db ? sqlite3_errmsg(db) : "out of memory";
    if (sys != 0) {
        char os[128];
        if (strerror_r(sys, os, sizeof os) != 0)
            snprintf(os, sizeof os, "errno %d", sys);
        snprintf(buf, len, "%s (%s)", msg, os);
    } else {
        snprintf(buf, len, "%s", msg);
    }
}

static int is_corrupt_code(int rc)
{
    rc &= 0xff;
    return rc == SQLITE_CORRUPT || rc == SQLITE_NOTADB;
}

static char *path_with(const char *path, const char *suffix)
{
    size_t a = strlen(path), b = strlen(suffix);
    char *s = malloc(a + b + 1);
    if (s) {
        memcpy(s, path, a);
        memcpy(s + a, suffix, b + 1);
    }
    return s;
}

/* Runs a statement that returns at most one text value (a PRAGMA that
   answers, or a SELECT); copies the first column of the first row into out
   ("" when no row).  Returns the SQLite result code (SQLITE_OK on success). */
/* The first column of the statement's first row as text ("" when there is
   no row) into out; finalizes st.  Returns an SQLite code. */
static int first_text(sqlite3_stmt *st, char *out, size_t outlen)
{
    out[0] = '\0';
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        const unsigned char *t = sqlite3_column_text(st, 0);
        snprintf(out, outlen, "%s", t ? (const char *)t : "");
        rc = SQLITE_OK;
    } else if (rc == SQLITE_DONE) {
        rc = SQLITE_OK;
    }
    sqlite3_finalize(st);
    return rc;
}

static int query_text(sqlite3 *db, const char *sql, char *out, size_t outlen)
{
    sqlite3_stmt *st = NULL;
    int rc = sqlite3_prepare_v2(db, sql, -1, &st, NULL);
    return rc != SQLITE_OK ? rc : first_text(st, out, outlen);
}

/* ---------------------------------------------------------- cache_prepare */

typedef enum {
    CHECK_OK,    /* our schema, intact */
    CHECK_EMPTY, /* a database without any table (e.g. a 0-byte file) */
    CHECK_BAD,   /* not a database, corrupt or foreign: move aside */
    CHECK_FAILED /* could not tell (busy, I/O, ...): leave it alone */
} check_result;

/* Classifies a failed SQLite call: corruption -> CHECK_BAD, else CHECK_FAILED. */
static check_result check_failure(sqlite3 *db, int rc, const char *what, char *why, size_t len)
{
    char msg[256];
    sqlite_reason(db, msg, sizeof msg);
    snprintf(why, len, "%s: %s", what, msg);
    /* A header claiming a schema format this SQLite cannot read comes back
       as a plain SQLITE_ERROR with this text (no code of its own): the file
       is as unusable as a corrupt one, and is moved aside the same way. */
    int unreadable =
        (rc & 0xff) == SQLITE_ERROR && strcmp(sqlite3_errmsg(db), "unsupported file format") == 0;
    return is_corrupt_code(rc) || unreadable ? CHECK_BAD : CHECK_FAILED;
}

/* The stored CREATE text of table name, or "" when there is none. */
static int table_sql(sqlite3 *db, const char *name, char *out, size_t outlen)
{
    sqlite3_stmt *st = NULL;
    int rc = sqlite3_prepare_v2(
        db, "SELECT sql FROM sqlite_schema WHERE type = 'table' AND name = ?1", -1, &st, NULL);
    if (rc != SQLITE_OK)
        return rc;
    sqlite3_bind_text(st, 1, name, -1, SQLITE_STATIC);
    return first_text(st, out, outlen);
}

/* Schema, meta version and integrity of an open database; *version is the
   schema version found (1 or 2) when CHECK_OK. */
static check_result check_db(sqlite3 *db, int *version, char *why, size_t len)
{
    char buf[512];
    int rc;

    *version = 0;
    /* The first read of the file: garbage fails here with SQLITE_NOTADB. */
    rc = query_text(
        db, "SELECT count(*) FROM sqlite_schema WHERE name NOT LIKE 'sqlite\\_%' ESCAPE '\\'", buf,
        sizeof buf);
    if (rc != SQLITE_OK)
        return check_failure(db, rc, "reading the schema", why, len);
    long objects = strtol(buf, NULL, 10);

    if (objects > 0) {
        rc = query_text(db,
                        "SELECT type || ' ' || name FROM sqlite_schema "
                        "WHERE name NOT LIKE 'sqlite\\_%' ESCAPE '\\' "
                        "AND name NOT IN ('results', 'meta') LIMIT 1",
                        buf, sizeof buf);
        if (rc != SQLITE_OK)
            return check_failure(db, rc, "reading the schema", why, len);
        if (buf[0] != '\0') {
            snprintf(why, len, "foreign schema (unexpected %.200s)", buf);
            return CHECK_BAD;
        }
        rc = table_sql(db, "meta", buf, sizeof buf);
        if (rc != SQLITE_OK)
            return check_failure(db, rc, "reading the schema", why, len);
        if (strcmp(buf, "CREATE TABLE " META_DEF) != 0) {
            snprintf(why, len, "foreign schema (table meta %s)", buf[0] ? "differs" : "missing");
            return CHECK_BAD;
        }
        /* The results table says which version this is; meta must agree. */
        rc = table_sql(db, "results", buf, sizeof buf);
        if (rc != SQLITE_OK)
            return check_failure(db, rc, "reading the schema", why, len);
        const char *want;
        if (strcmp(buf, "CREATE TABLE " RESULTS_DEF) == 0) {
            want = CACHE_SCHEMA_VERSION;
        } else if (strcmp(buf, "CREATE TABLE " RESULTS_DEF_V1) == 0) {
            want = "1";
        } else {
            snprintf(why, len, "foreign schema (table results %s)", buf[0] ? "differs" : "missing");
            return CHECK_BAD;
        }
        rc =
            query_text(db, "SELECT value FROM meta WHERE name = 'schema_version'", buf, sizeof buf);
        if (rc != SQLITE_OK)
            return check_failure(db, rc, "reading meta", why, len);
        if (strcmp(buf, want) != 0) {
            snprintf(why, len, "foreign schema (version '%.100s', its tables are version %s)", buf,
                     want);
            return CHECK_BAD;
        }
        *version = (int)strtol(want, NULL, 10);
    }

    rc = query_text(db, "PRAGMA integrity_check(1)", buf, sizeof buf);
    if (rc != SQLITE_OK)
        return check_failure(db, rc, "integrity check", why, len);
    if (strcmp(buf, "ok") != 0) {
        snprintf(why, len, "integrity check failed: %.300s", buf);
        return CHECK_BAD;
    }
    return objects > 0 ? CHECK_OK : CHECK_EMPTY;
}

/* WAL mode (persistent in the file); 0 or -1 with why. */
static int set_wal(sqlite3 *db, char *why, size_t len)
{
    char mode[64];
    int rc = query_text(db, "PRAGMA journal_mode=WAL", mode, sizeof mode);
    if (rc != SQLITE_OK) {
        char msg[256];
        sqlite_reason(db, msg, sizeof msg);
        snprintf(why, len, "cannot set WAL mode: %s", msg);
        return -1;
    }
    if (strcmp(mode, "wal") != 0) {
        snprintf(why, len, "cannot set WAL mode (journal mode is '%s')", mode);
        return -1;
    }
    return 0;
}

/* Runs sql (several statements, the last of them COMMIT) as one
   transaction; 0, or -1 with why (rolled back). */
static int exec_txn(sqlite3 *db, const char *sql, const char *what, char *why, size_t len)
{
    char *errmsg = NULL;
    int rc = sqlite3_exec(db, sql, NULL, NULL, &errmsg);
    if (rc != SQLITE_OK) {
        char msg[256];
        sqlite_reason(db, msg, sizeof msg);
        snprintf(why, len, "%s: %s", what, errmsg ? errmsg : msg);
        sqlite3_free(errmsg);
        if (!sqlite3_get_autocommit(db))
            sqlite3_exec(db, "ROLLBACK", NULL, NULL, NULL);
        return -1;
    }
    return 0;
}

static int create_schema(sqlite3 *db, char *why, size_t len)
{
    if (set_wal(db, why, len) != 0)
        return -1;
    return exec_txn(db,
                    "PRAGMA synchronous=NORMAL;"
                    "BEGIN IMMEDIATE;"
                    "CREATE TABLE IF NOT EXISTS " RESULTS_DEF ";"
                    "CREATE TABLE IF NOT EXISTS " META_DEF ";"
                    "INSERT OR IGNORE INTO meta(name, value) "
                    "VALUES ('schema_version', '" CACHE_SCHEMA_VERSION "');"
                    "INSERT OR IGNORE INTO meta(name, value) VALUES ('stored_bytes', '0');"
                    "COMMIT;",
                    "cannot create the schema", why, len);
}

/* A version-1 file made version 2 in one transaction: the rows keep their
   ids (the age order) and their bodies, stored raw (enc 0).  Renaming the
   old table first keeps the new table's stored CREATE text exactly ours
   (SQLite quotes a name that ALTER TABLE RENAME writes).  The copy leaves
   the old table's pages free inside the file, doubling it: VACUUM gives them
   back, and the checkpoint empties the WAL that both wrote (this connection
   does not checkpoint on close).  Both are only housekeeping: their failure
   (a full disk) leaves a good version-2 file.  For a version-2 file,
   stored_bytes is recomputed, as at every start. */
static int upgrade_or_recount(sqlite3 *db, int version, char *why, size_t len)
{
    if (version == 1) {
        int rc = exec_txn(
            db,
            "BEGIN IMMEDIATE;"
            "ALTER TABLE results RENAME TO results_v1;"
            "CREATE TABLE " RESULTS_DEF ";"
            "INSERT INTO results(id, created, size, enc, key, body) "
            "SELECT id, created, length(CAST(key AS BLOB)) + length(CAST(body AS BLOB)),"
            " 0, key, body FROM results_v1 ORDER BY id;"
            "DROP TABLE results_v1;"
            "UPDATE meta SET value = '" CACHE_SCHEMA_VERSION "' WHERE name = 'schema_version';"
            "INSERT OR REPLACE INTO meta(name, value) VALUES ('stored_bytes', "
            "(SELECT coalesce(sum(size), 0) FROM results));"
            "COMMIT;",
            "cannot upgrade the schema from version 1", why, len);
        if (rc == 0) {
            sqlite3_exec(db, "VACUUM", NULL, NULL, NULL);
            sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE)", NULL, NULL, NULL);
        }
        return rc;
    }
    return exec_txn(db,
                    "BEGIN IMMEDIATE;"
                    "INSERT OR REPLACE INTO meta(name, value) VALUES ('stored_bytes', "
                    "(SELECT coalesce(sum(size), 0) FROM results));"
                    "COMMIT;",
                    "cannot count the stored bytes", why, len);
}

/* Busy handler: sleeps of 20 us doubling to 1 ms, up to about CACHE_BUSY_MS
   in all.  SQLite's own (sqlite3_busy_timeout) steps through 1..100 ms,
   which puts tens of milliseconds into the tail whenever two workers
   commit at once; a commit here holds the lock for microseconds. */
static int busy_wait(void *arg, int count)
{
    (void)arg;
    long us = count < 6 ? 20L << count : 1000L;
    long spent = count < 6 ? 20L * ((1L << count) - 1) : 1260L + 1000L * (count - 6);
    if (spent >= 1000L * CACHE_BUSY_MS)
        return 0;
    struct timespec ts = {0, us * 1000L};
    nanosleep(&ts, NULL);
    return 1;
}

/* Opens path (creating it when create) with the busy timeout; NULL with why. */
static sqlite3 *open_db(const char *path, int create, char *why, size_t len)
{
    sqlite3 *db = NULL;
    int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
    int rc = sqlite3_open_v2(path, &db, flags, NULL);
    if (rc != SQLITE_OK) {
        char msg[256];
        sqlite_reason(db, msg, sizeof msg);
        snprintf(why, len, "cannot open: %s", msg);
        sqlite3_close(db);
        return NULL;
    }
    sqlite3_busy_handler(db, busy_wait, NULL);
    /* Checking an existing file must not change it: no checkpoint on close,
       so a bad file keeps its -wal as found (and a good one loses nothing). */
    if (!create)
        sqlite3_db_config(db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, (int *)NULL);
    if (sqlite3_db_readonly(db, "main") == 1) {
        snprintf(why, len, "the file is read-only");
        sqlite3_close(db);
        return NULL;
    }
    return db;
}

/* A fresh database at path (which does not exist any more). */
static int create_fresh(const char *path, char *why, size_t len)
{
    sqlite3 *db = open_db(path, 1, why, len);
    if (!db) {
        /* SQLite's errno is that of its read-only retry (ENOENT): name the
           directory's problem instead when there is one. */
        char *dir = path_with(path, "");
        if (dir) {
            char *slash = strrchr(dir, '/');
            const char *d = ".";
            if (slash == dir) {
                d = "/";
            } else if (slash) {
                *slash = '\0';
                d = dir;
            }
            if (access(d, W_OK | X_OK) != 0)
                snprintf(why, len, "cannot create the database: directory %s: %s", d,
                         strerror(errno));
            free(dir);
        }
        return -1;
    }
    int rc = create_schema(db, why, len);
    sqlite3_close(db);
    return rc;
}

static int unlink_if_present(const char *path)
{
    return unlink(path) == 0 || errno == ENOENT ? 0 : -1;
}

/* path -> path.corrupt, path-wal -> path.corrupt-wal, path-shm -> ...-shm.
   0, or -1 with why. */
static int move_aside(const char *path, char *why, size_t len)
{
    static const char *const from_sfx[3] = {"", "-wal", "-shm"};
    static const char *const to_sfx[3] = {".corrupt", ".corrupt-wal", ".corrupt-shm"};
    int ret = 0;
    char *from[3], *to[3];
    for (int i = 0; i < 3; i++) {
        from[i] = path_with(path, from_sfx[i]);
        to[i] = path_with(path, to_sfx[i]);
        if (!from[i] || !to[i])
            ret = -1;
    }
    if (ret != 0) {
        snprintf(why, len, "out of memory");
        goto done;
    }
    /* An older .corrupt's -wal must not pair with the new .corrupt. */
    for (int i = 1; i < 3 && ret == 0; i++)
        if (unlink_if_present(to[i]) != 0) {
            snprintf(why, len, "cannot remove %s: %s", to[i], strerror(errno));
            ret = -1;
        }
    for (int i = 0; i < 3 && ret == 0; i++) {
        if (rename(from[i], to[i]) == 0 || (i > 0 && errno == ENOENT))
            continue;
        snprintf(why, len, "cannot move %s aside: %s", from[i], strerror(errno));
        ret = -1;
    }
done:
    for (int i = 0; i < 3; i++) {
        free(from[i]);
        free(to[i]);
    }
    return ret;
}

/* The stale -wal/-shm of a database file that is gone. */
static void remove_orphans(const char *path)
{
    char *wal = path_with(path, "-wal"), *shm = path_with(path, "-shm");
    if (wal)
        unlink_if_present(wal);
    if (shm)
        unlink_if_present(shm);
    free(wal);
    free(shm);
}

/* The start of cache_prepare and cache_recover: nothing rebuilt, no
   warning yet; -1 (with the warning) when there is no path. */
static int report_start(const char *path, int *rebuilt, char *warn, size_t warnlen)
{
    *rebuilt = 0;
    put_str(warn, warnlen, "");
    if (!path || !*path) {
        put_str(warn, warnlen, "cache: no database path");
        return -1;
    }
    return 0;
}

int cache_prepare(const char *path, int *rebuilt, char *warn, size_t warnlen)
{
    char why[768];
    int dummy;
    if (!rebuilt)
        rebuilt = &dummy;
    if (report_start(path, rebuilt, warn, warnlen) != 0)
        return -1;

    struct stat st;
    if (stat(path, &st) != 0) {
        if (errno != ENOENT) {
            warnf(warn, warnlen, "cache: %s: %s", path, strerror(errno));
            return -1;
        }
        remove_orphans(path);
        if (create_fresh(path, why, sizeof why) != 0) {
            warnf(warn, warnlen, "cache: %s: %s", path, why);
            return -1;
        }
        return 0;
    }
    if (!S_ISREG(st.st_mode)) {
        warnf(warn, warnlen, "cache: %s: not a regular file", path);
        return -1;
    }

    check_result cr;
    if (st.st_size > 0 && st.st_size < 512) {
        /* A database is 0 bytes (empty, or all in its -wal) or whole pages of
           512 bytes or more; SQLite itself reads a 1-byte file as empty. */
        snprintf(why, sizeof why, "not a database (%lld bytes)", (long long)st.st_size);
        cr = CHECK_BAD;
    } else {
        sqlite3 *db = open_db(path, 0, why, sizeof why);
        if (!db) {
            warnf(warn, warnlen, "cache: %s: %s", path, why);
            return -1;
        }
        int version = 0;
        cr = check_db(db, &version, why, sizeof why);
        if (cr == CHECK_OK || cr == CHECK_EMPTY) {
            int rc = cr == CHECK_EMPTY ? create_schema(db, why, sizeof why)
                                       : set_wal(db, why, sizeof why);
            if (rc == 0 && cr == CHECK_OK)
                rc = upgrade_or_recount(db, version, why, sizeof why);
            sqlite3_close(db);
            if (rc == 0)
                return 0;
            warnf(warn, warnlen, "cache: %s: %s", path, why);
            return -1;
        }
        sqlite3_close(db);
    }
    if (cr == CHECK_FAILED) {
        warnf(warn, warnlen, "cache: %s: %s (file left in place)", path, why);
        return -1;
    }

    char reason[768];
    snprintf(reason, sizeof reason, "%s", why);
    if (move_aside(path, why, sizeof why) != 0) {
        warnf(warn, warnlen, "cache: %s is unusable (%s) and %s", path, reason, why);
        return -1;
    }
    if (create_fresh(path, why, sizeof why) != 0) {
        warnf(warn, warnlen, "cache: %s was unusable (%s), moved to %s.corrupt; new database: %s",
              path, reason, path, why);
        return -1;
    }
    *rebuilt = 1;
    warnf(warn, warnlen, "cache: %s was unusable (%s); moved to %s.corrupt, new cache created",
          path, reason, path);
    return 0;
}

/* -------------------------------------------------------------- connection */

static void set_err(cache_db *c, const char *what)
{
    char msg[256];
    sqlite_reason(c->db, msg, sizeof msg);
    c->code = sqlite3_extended_errcode(c->db);
    snprintf(c->err, sizeof c->err, "%s: %s (code %d)", what, msg, c->code);
}

/* A failed lookup on a connection with a sink tells it when the failure
   says something about the file (the writer's cw_report). */
static void report_failure(cache_db *c)
{
    cache_failure f = cache_failure_of(c);
    if (c->sink && f != CACHE_FAIL_TRANSIENT)
        c->sink->report(c->sink_ctx, c->gen, (int)f, c->err);
}

static int prepare_stmt(cache_db *c, const char *sql, sqlite3_stmt **st)
{
    if (sqlite3_prepare_v3(c->db, sql, -1, SQLITE_PREPARE_PERSISTENT, st, NULL) == SQLITE_OK)
        return 0;
    set_err(c, "prepare");
    return -1;
}

void cache_close(cache_db *c)
{
    if (!c)
        return;
    sqlite3_stmt *all[] = {c->get,      c->put,    c->old_size, c->oldest,    c->count,
                           c->sum_upto, c->evict,  c->scan,     c->get_bytes, c->set_bytes,
                           c->begin,    c->commit, c->rollback};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        sqlite3_finalize(all[i]);
    sqlite3_close(c->db);
    cc_free(c->codec);
    free(c);
}

cache_db *cache_open(const char *path, long max_rows)
{
    if (!path || max_rows <= 0)
        return NULL;
    cache_db *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->max_rows = max_rows;
    c->keep = max_rows - max_rows / 10;
    c->put_bytes = -1;
    snprintf(c->err, sizeof c->err, "no error");
    if (!(c->codec = cc_new())) {
        free(c);
        return NULL;
    }
    /* No SQLITE_OPEN_CREATE: a missing file means cache_prepare was not run. */
    if (sqlite3_open_v2(path, &c->db, SQLITE_OPEN_READWRITE, NULL) != SQLITE_OK) {
        cache_close(c);
        return NULL;
    }
    sqlite3_busy_handler(c->db, busy_wait, NULL);
    char why[256];
    /* secure_delete off: zeroing the pages of evicted rows (Debian builds
       SQLite with it on) would write every evicted byte once more. */
    if (sqlite3_db_readonly(c->db, "main") == 1 || set_wal(c->db, why, sizeof why) != 0 ||
        sqlite3_exec(c->db, "PRAGMA synchronous=NORMAL; PRAGMA secure_delete=OFF", NULL, NULL,
                     NULL) != SQLITE_OK ||
        prepare_stmt(c, "SELECT enc, body FROM results WHERE key = ?1", &c->get) != 0 ||
        prepare_stmt(c,
                     "INSERT OR REPLACE INTO results(created, size, enc, key, body) "
                     "VALUES (?1, ?2, ?3, ?4, ?5)",
                     &c->put) != 0 ||
        prepare_stmt(c, "SELECT size FROM results WHERE key = ?1", &c->old_size) != 0 ||
        prepare_stmt(c, "SELECT min(id) FROM results", &c->oldest) != 0 ||
        prepare_stmt(c, "SELECT count(*) FROM results", &c->count) != 0 ||
        prepare_stmt(c, "SELECT coalesce(sum(size), 0) FROM results WHERE id <= ?1",
                     &c->sum_upto) != 0 ||
        prepare_stmt(c, "DELETE FROM results WHERE id <= ?1", &c->evict) != 0 ||
        prepare_stmt(c, "SELECT id, size FROM results ORDER BY id", &c->scan) != 0 ||
        prepare_stmt(c, STORED_BYTES_SQL, &c->get_bytes) != 0 ||
        prepare_stmt(c, SET_STORED_BYTES_SQL, &c->set_bytes) != 0 ||
        prepare_stmt(c, "BEGIN IMMEDIATE", &c->begin) != 0 ||
        prepare_stmt(c, "COMMIT", &c->commit) != 0 ||
        prepare_stmt(c, "ROLLBACK", &c->rollback) != 0) {
        cache_close(c);
        return NULL;
    }
    return c;
}

void cache_limit_bytes(cache_db *c, long long max_bytes)
{
    if (c)
        c->max_bytes = max_bytes > 0 ? max_bytes : 0;
}

void cache_use_sink(cache_db *c, const cache_sink *sink, void *ctx)
{
    if (c) {
        c->sink = sink;
        c->sink_ctx = ctx;
    }
}

const char *cache_last_error(const cache_db *c)
{
    return c ? c->err : "no cache connection";
}

cache_rc cache_get(cache_db *c, const char *key, char **body, size_t *len)
{
    if (body)
        *body = NULL;
    if (len)
        *len = 0;
    if (!c)
        return CACHE_ERR;
    if (!key || !body || !len) {
        snprintf(c->err, sizeof c->err, "get: NULL argument");
        return CACHE_ERR;
    }
    /* Queued answers first: one that is not there now has been committed
       (the writer leaves an entry queued until its commit returns). */
    if (c->sink && c->sink->find(c->sink_ctx, key, body, len) == CACHE_OK)
        return CACHE_OK;
    c->code = 0;
    cache_rc ret = CACHE_ERR;
    double deadline = clock_ms() + CACHE_BUSY_MS;
    int rc;
    for (;;) {
        if (sqlite3_bind_text(c->get, 1, key, -1, SQLITE_STATIC) != SQLITE_OK) {
            set_err(c, "get");
            goto out;
        }
        rc = sqlite3_step(c->get);
        if ((rc & 0xff) != SQLITE_BUSY || clock_ms() >= deadline)
            break;
        sqlite3_reset(c->get);
        sqlite3_sleep(1);
    }
    if (rc == SQLITE_DONE) {
        ret = CACHE_MISS;
    } else if (rc == SQLITE_ROW) {
        int enc = sqlite3_column_int(c->get, 0);
        const void *b = sqlite3_column_blob(c->get, 1);
        int n = sqlite3_column_bytes(c->get, 1);
        if (n > 0 && !b) {
            set_err(c, "get");
            goto out;
        }
        if (cc_decode(c->codec, enc, b, (size_t)n, body, len) != 0) {
            snprintf(c->err, sizeof c->err,
                     "get: the stored body (%d bytes, encoding %d) does not decode", n, enc);
            goto out;
        }
        ret = CACHE_OK;
    } else {
        set_err(c, "get");
        report_failure(c);
    }
out:
    sqlite3_reset(c->get);
    sqlite3_clear_bindings(c->get);
    return ret;
}

/* Steps a statement that returns no row, retrying on SQLITE_BUSY until the
   deadline (the busy handler covers most waits; this covers the BUSY that
   SQLite returns without calling it).  Returns the final result code. */
static int step_retry(cache_db *c, sqlite3_stmt *st, double deadline, const char *what)
{
    for (;;) {
        int rc = sqlite3_step(st);
        if (rc != SQLITE_DONE && rc != SQLITE_ROW)
            set_err(c, what);
        sqlite3_reset(st);
        if ((rc & 0xff) != SQLITE_BUSY || clock_ms() >= deadline)
            return rc;
        sqlite3_sleep(1);
    }
}

/* The first column of a one-row statement as an integer (bound already);
   0 or -1 (error set).  Resets st. */
static int step_int64(cache_db *c, sqlite3_stmt *st, sqlite3_int64 *out, const char *what)
{
    int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW)
        *out = sqlite3_column_int64(st, 0);
    else
        set_err(c, what);
    sqlite3_reset(st);
    sqlite3_clear_bindings(st);
    return rc == SQLITE_ROW ? 0 : -1;
}

/* Deletes every row with id <= cutoff, subtracting their bytes from *total;
   0 or -1 (error set). */
static int evict_upto(cache_db *c, sqlite3_int64 cutoff, sqlite3_int64 *total)
{
    sqlite3_int64 freed = 0;
    sqlite3_bind_int64(c->sum_upto, 1, cutoff);
    if (step_int64(c, c->sum_upto, &freed, "put: evicted bytes") != 0)
        return -1;
    sqlite3_bind_int64(c->evict, 1, cutoff);
    int rc = sqlite3_step(c->evict);
    if (rc != SQLITE_DONE)
        set_err(c, "put: eviction");
    sqlite3_reset(c->evict);
    if (rc == SQLITE_DONE)
        c->put_rows -= sqlite3_changes(c->db);
    *total -= freed;
    return rc == SQLITE_DONE ? 0 : -1;
}

/* The eviction inside the put transaction, by rows then by bytes: 0 or -1
   (error set).  *total: the stored bytes, updated. */
static int evict(cache_db *c, sqlite3_int64 *total)
{
    sqlite3_int64 newest = sqlite3_last_insert_rowid(c->db), oldest = 0;
    if (step_int64(c, c->oldest, &oldest, "put: oldest row") != 0)
        return -1;
    if (newest - oldest + 1 > (sqlite3_int64)c->max_rows &&
        evict_upto(c, newest - (sqlite3_int64)c->keep, total) != 0)
        return -1;
    if (c->max_bytes <= 0 || *total <= c->max_bytes)
        return 0;

    /* The oldest rows, until what is left fits in 90% of the bound. */
    sqlite3_int64 target = c->max_bytes - c->max_bytes / 10, freed = 0, cutoff = -1;
    int rc = SQLITE_DONE;
    while (*total - freed > target && (rc = sqlite3_step(c->scan)) == SQLITE_ROW) {
        cutoff = sqlite3_column_int64(c->scan, 0);
        freed += sqlite3_column_int64(c->scan, 1);
    }
    if (*total - freed > target && rc != SQLITE_DONE) {
        set_err(c, "put: eviction scan");
        sqlite3_reset(c->scan);
        return -1;
    }
    sqlite3_reset(c->scan);
    return cutoff < 0 ? 0 : evict_upto(c, cutoff, total);
}

/* One insert inside the transaction; *total updated.  0 or -1 (error set). */
static int insert_row(cache_db *c, const char *key, int enc, const void *data, size_t n,
                      sqlite3_int64 *total)
{
    sqlite3_int64 size = (sqlite3_int64)(strlen(key) + n), old = 0;
    sqlite3_bind_text(c->old_size, 1, key, -1, SQLITE_STATIC);
    int rc = sqlite3_step(c->old_size);
    if (rc == SQLITE_ROW)
        old = sqlite3_column_int64(c->old_size, 0);
    else if (rc != SQLITE_DONE)
        set_err(c, "put: replaced row");
    sqlite3_reset(c->old_size);
    sqlite3_clear_bindings(c->old_size);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
        return -1;
    c->put_rows += rc == SQLITE_DONE; /* no row replaced: one more */

    rc = sqlite3_bind_int64(c->put, 1, (sqlite3_int64)time(NULL));
    if (rc == SQLITE_OK)
        rc = sqlite3_bind_int64(c->put, 2, size);
    if (rc == SQLITE_OK)
        rc = sqlite3_bind_int(c->put, 3, enc);
    if (rc == SQLITE_OK)
        rc = sqlite3_bind_text(c->put, 4, key, -1, SQLITE_STATIC);
    if (rc == SQLITE_OK)
        rc = n > 0 ? sqlite3_bind_blob64(c->put, 5, data, (sqlite3_uint64)n, SQLITE_STATIC)
                   : sqlite3_bind_zeroblob(c->put, 5, 0);
    if (rc == SQLITE_OK)
        rc = sqlite3_step(c->put);
    if (rc != SQLITE_DONE)
        set_err(c, "put: insert");
    sqlite3_reset(c->put);
    sqlite3_clear_bindings(c->put);
    if (rc != SQLITE_DONE)
        return -1;
    *total += size - old;
    return 0;
}

cache_rc cache_put_batch(cache_db *c, const cache_item *items, size_t n)
{
    if (!c)
        return CACHE_ERR;
    if (!items && n > 0) {
        snprintf(c->err, sizeof c->err, "put: NULL argument");
        return CACHE_ERR;
    }
    for (size_t i = 0; i < n; i++)
        if (!items[i].key || (!items[i].body && items[i].len > 0)) {
            snprintf(c->err, sizeof c->err, "put: NULL argument");
            return CACHE_ERR;
        }
    if (n == 0)
        return CACHE_OK;
    c->code = 0;
    c->put_rows = 0;

    /* Compress before taking the write lock: other writers wait only for
       the inserts. */
    typedef struct {
        int enc;
        void *frame; /* NULL: the body is stored raw */
        size_t len;
    } encoded;
    encoded *e = calloc(n, sizeof *e);
    if (!e) {
        snprintf(c->err, sizeof c->err, "put: out of memory");
        return CACHE_ERR;
    }
    cache_rc ret = CACHE_ERR;
    sqlite3_int64 total = 0;
    double deadline;
    int rc;
    for (size_t i = 0; i < n; i++)
        if (cc_encode(c->codec, items[i].body, items[i].len, &e[i].enc, &e[i].frame, &e[i].len) !=
            0) {
            snprintf(c->err, sizeof c->err, "put: compression failed (out of memory?)");
            goto done;
        }

    deadline = clock_ms() + CACHE_BUSY_MS;
    if (step_retry(c, c->begin, deadline, "put: begin") != SQLITE_DONE)
        goto done;
    if (step_int64(c, c->get_bytes, &total, "put: stored bytes") != 0)
        goto fail;
    for (size_t i = 0; i < n; i++) {
        const void *data = e[i].frame ? e[i].frame : (const void *)items[i].body;
        size_t len = e[i].frame ? e[i].len : items[i].len;
        if (insert_row(c, items[i].key, e[i].enc, data, len, &total) != 0)
            goto fail;
    }
    if (evict(c, &total) != 0)
        goto fail;
    sqlite3_bind_int64(c->set_bytes, 1, total);
    rc = sqlite3_step(c->set_bytes);
    if (rc != SQLITE_DONE)
        set_err(c, "put: stored bytes");
    sqlite3_reset(c->set_bytes);
    sqlite3_clear_bindings(c->set_bytes);
    if (rc != SQLITE_DONE)
        goto fail;

    if (step_retry(c, c->commit, deadline, "put: commit") != SQLITE_DONE)
        goto fail;
    c->put_bytes = total;
    ret = CACHE_OK;
    goto done;

fail:
    if (!sqlite3_get_autocommit(c->db)) {
        sqlite3_step(c->rollback);
        sqlite3_reset(c->rollback);
    }
done:
    for (size_t i = 0; i < n; i++)
        free(e[i].frame);
    free(e);
    return ret;
}

cache_rc cache_put(cache_db *c, const char *key, const char *body, size_t len)
{
    if (!c)
        return CACHE_ERR;
    if (!key || (!body && len > 0)) {
        snprintf(c->err, sizeof c->err, "put: NULL argument");
        return CACHE_ERR;
    }
    if (c->sink)
        return c->sink->submit(c->sink_ctx, key, body, len);
    cache_item item = {key, body, len};
    return cache_put_batch(c, &item, 1);
}

long cache_count(cache_db *c)
{
    if (!c)
        return -1;
    long n = -1;
    int rc = sqlite3_step(c->count);
    if (rc == SQLITE_ROW)
        n = (long)sqlite3_column_int64(c->count, 0);
    else
        set_err(c, "count");
    sqlite3_reset(c->count);
    return n;
}

void cache_put_totals(const cache_db *c, long long *rows_added, long long *stored_bytes)
{
    *rows_added = c ? c->put_rows : 0;
    *stored_bytes = c ? c->put_bytes : -1;
}

long long cache_stored_bytes(cache_db *c)
{
    if (!c)
        return -1;
    sqlite3_int64 n = -1;
    return step_int64(c, c->get_bytes, &n, "stored bytes") == 0 ? (long long)n : -1;
}

/* ------------------------------------------------- failures while running */

cache_failure cache_failure_of(const cache_db *c)
{
    if (!c || c->code == 0)
        return CACHE_FAIL_TRANSIENT;
    if (c->code == SQLITE_READONLY_DBMOVED)
        return CACHE_FAIL_MOVED;
    switch (c->code & 0xff) {
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
        return CACHE_FAIL_CORRUPT;
    case SQLITE_FULL:
    case SQLITE_READONLY:
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
        return CACHE_FAIL_UNUSABLE;
    default:
        return CACHE_FAIL_TRANSIENT;
    }
}

void cache_set_generation(cache_db *c, unsigned long gen)
{
    if (c)
        c->gen = gen;
}

unsigned long cache_generation(const cache_db *c)
{
    return c ? c->gen : 0;
}

void cache_close_moved(cache_db *c)
{
    if (c && c->db)
        sqlite3_db_config(c->db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, (int *)NULL);
    cache_close(c);
}

int cache_recover(const char *path, int corrupt, int *rebuilt, char *warn, size_t warnlen)
{
    char why[768];
    int dummy;
    if (!rebuilt)
        rebuilt = &dummy;
    if (report_start(path, rebuilt, warn, warnlen) != 0)
        return -1;
    if (!corrupt) {
        /* The -wal and -shm at path are the old file's: a new file must
           not be read through them. */
        remove_orphans(path);
        return cache_prepare(path, rebuilt, warn, warnlen);
    }
    if (move_aside(path, why, sizeof why) != 0) {
        warnf(warn, warnlen, "cache: %s is corrupt and %s", path, why);
        return -1;
    }
    if (create_fresh(path, why, sizeof why) != 0) {
        warnf(warn, warnlen, "cache: %s was corrupt, moved to %s.corrupt; new database: %s", path,
              path, why);
        return -1;
    }
    *rebuilt = 1;
    warnf(warn, warnlen, "cache: %s was corrupt; moved to %s.corrupt, new cache created", path,
          path);
    return 0;
}
