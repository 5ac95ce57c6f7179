/*
 * cache_writer.c - the queue and the writer thread (see cache_writer.h).
 *
 * The queue is a ring of queue_rows slots under one mutex.  Submitters
 * append at the tail; the writer commits the first n entries in place,
 * without taking them out, and pops them only after cache_put_batch has
 * returned: so an entry is findable until SQLite has it, and its key and
 * body, which nobody else writes, can be read by the writer outside the
 * lock.  A lookup compares a 64-bit hash before the key; `pending` lets a
 * lookup skip the mutex when nothing is queued, the usual case for a hit.
 *
 * The state (on, the generation, the reason) is written by the writer thread
 * only, under the mutex; on and gen are atomics as well, so that
 * cw_connection reads them without it.  The file checks, the recovery and
 * the tries to turn back on run in the writer thread outside the lock.
 */
#include "cache_writer.h"

#include "clock.h"

#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#define LOG_EVERY_MS   1000.0 /* at most one drop (or failure) line a second */
#define REASON_LEN     512
#define FIRST_RETRY_MS 1000.0 /* first try to turn back on, ms after turning off */

typedef struct {
    uint64_t hash;
    char *key;  /* one allocation: key, NUL, body, NUL */
    char *body; /* points into key's allocation */
    size_t len;
    double t; /* when queued, CLOCK_MONOTONIC ms */
} entry;

struct cache_writer {
    cache_db *db; /* the writer thread's own connection (NULL while off) */
    char *path;
    cw_config cfg;
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t wake; /* submitters -> writer */
    pthread_cond_t idle; /* writer -> cw_flush */
    entry *ring;
    size_t head, count, bytes;    /* bytes: of the queued keys and bodies */
    atomic_size_t pending;        /* = count, readable without the lock */
    atomic_llong g_rows, g_bytes; /* the gauges of cw_stats (written by the writer thread) */
    int stopping;
    int dropping;       /* inside a burst of drops (reset by an accepted put) */
    double drop_logged; /* ms of the last drop line */
    double fail_logged;
    cw_stats st;
    /* The state (written by the writer thread, under mu). */
    atomic_int on;
    atomic_ulong gen;
    char reason[REASON_LEN]; /* why off */
    /* A report (cw_report), under mu; 0: none. */
    cache_failure report;
    char report_why[REASON_LEN];
    /* The writer thread's own. */
    dev_t dev; /* of the file its connection has open */
    ino_t ino;
    off_t size;        /* the largest size seen */
    double next_check; /* ms: the next check of the file, or try to turn on */
    double retry_ms;   /* while off: the wait before the next try */
};

static uint64_t hash_key(const char *key)
{
    uint64_t h = 14695981039346656037ull; /* FNV-1a */
    for (const unsigned char *p = (const unsigned char *)key; *p; p++)
        h = (h ^ *p) * 1099511628211ull;
    return h;
}

static entry *slot(cache_writer *w, size_t i)
{
    return &w->ring[(w->head + i) % w->cfg.queue_rows];
}

/* The queued entry for key (lock held), or NULL. */
static entry *find_locked(cache_writer *w, const char *key, uint64_t h)
{
    for (size_t i = 0; i < w->count; i++) {
        entry *e = slot(w, i);
        if (e->hash == h && strcmp(e->key, key) == 0)
            return e;
    }
    return NULL;
}

void cw_config_default(cw_config *cfg)
{
    cfg->max_rows = 100000;
    cfg->max_bytes = 0;
    cfg->queue_rows = CW_QUEUE_ROWS;
    cfg->queue_bytes = CW_QUEUE_BYTES;
    cfg->batch_rows = CW_BATCH_ROWS;
    cfg->batch_ms = CW_BATCH_MS;
    cfg->check_ms = CW_CHECK_MS;
}

cache_rc cw_submit(cache_writer *w, const char *key, const char *body, size_t len)
{
    if (!w || !key || (!body && len > 0))
        return CACHE_DROPPED;
    size_t klen = strlen(key), need = klen + len;
    uint64_t h = hash_key(key);
    /* The copy is made before taking the lock, which other requests want. */
    char *copy = malloc(klen + len + 2);
    if (!copy)
        return CACHE_DROPPED;
    memcpy(copy, key, klen + 1);
    if (len > 0)
        memcpy(copy + klen + 1, body, len);
    copy[klen + 1 + len] = '\0';

    pthread_mutex_lock(&w->mu);
    if (w->stopping || find_locked(w, key, h)) {
        int stopping = w->stopping;
        pthread_mutex_unlock(&w->mu);
        free(copy);
        return stopping ? CACHE_DROPPED : CACHE_OK;
    }
    if (w->count == w->cfg.queue_rows || w->bytes + need > w->cfg.queue_bytes) {
        w->st.dropped++;
        double t = clock_ms();
        int log = !w->dropping && t - w->drop_logged >= LOG_EVERY_MS;
        w->dropping = 1;
        if (log)
            w->drop_logged = t;
        unsigned long long dropped = w->st.dropped;
        size_t queued = w->count;
        pthread_mutex_unlock(&w->mu);
        free(copy);
        if (log)
            fprintf(stderr,
                    "colimpact: cache: writer queue full (%zu answers waiting): not caching; "
                    "%llu dropped so far\n",
                    queued, dropped);
        return CACHE_DROPPED;
    }
    entry *e = slot(w, w->count);
    e->hash = h;
    e->key = copy;
    e->body = copy + klen + 1;
    e->len = len;
    e->t = clock_ms();
    w->count++;
    w->bytes += need;
    atomic_store(&w->pending, w->count);
    w->dropping = 0;
    w->st.accepted++;
    pthread_cond_signal(&w->wake);
    pthread_mutex_unlock(&w->mu);
    return CACHE_OK;
}

cache_rc cw_find(cache_writer *w, const char *key, char **body, size_t *len)
{
    *body = NULL;
    *len = 0;
    if (!w || !key || atomic_load(&w->pending) == 0)
        return CACHE_MISS;
    uint64_t h = hash_key(key);
    cache_rc rc = CACHE_MISS;
    pthread_mutex_lock(&w->mu);
    entry *e = find_locked(w, key, h);
    if (e && (*body = malloc(e->len + 1)) != NULL) {
        memcpy(*body, e->body, e->len + 1);
        *len = e->len;
        rc = CACHE_OK;
    }
    pthread_mutex_unlock(&w->mu);
    return rc;
}

/* Absolute CLOCK_MONOTONIC time ms from now (ms > 0). */
static struct timespec deadline_in(double ms)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    long long ns = (long long)ts.tv_nsec + (long long)(ms * 1e6) + 1;
    ts.tv_sec += (time_t)(ns / 1000000000LL);
    ts.tv_nsec = (long)(ns % 1000000000LL);
    return ts;
}

/* Maintenance is due (lock held): a report, or the time of the next check. */
static int check_due(cache_writer *w, double t)
{
    return !w->stopping && (w->report != CACHE_FAIL_TRANSIENT || t >= w->next_check);
}

/* Waits (lock held) until a batch is due (batch_rows queued, batch_ms past
   the oldest, or stopping) or the file is to be checked.  Returns the batch
   size (0: nothing to commit now). */
static size_t next_batch(cache_writer *w)
{
    double t;
    while (w->count == 0 && !w->stopping && !check_due(w, t = clock_ms())) {
        struct timespec ts = deadline_in(w->next_check - t);
        pthread_cond_timedwait(&w->wake, &w->mu, &ts);
    }
    while (w->count > 0 && w->count < w->cfg.batch_rows && !w->stopping) {
        double due = slot(w, 0)->t + w->cfg.batch_ms;
        t = clock_ms();
        if (t >= due)
            break;
        struct timespec ts = deadline_in(due - t);
        pthread_cond_timedwait(&w->wake, &w->mu, &ts);
    }
    return w->count < w->cfg.batch_rows ? w->count : w->cfg.batch_rows;
}

/* ------------------------------------------------------ the file, watched */

/* Sets the state (writer thread, lock not held). */
static void set_state(cache_writer *w, int on, const char *reason, int new_file)
{
    pthread_mutex_lock(&w->mu);
    snprintf(w->reason, sizeof w->reason, "%s", on ? "" : reason);
    if (new_file)
        atomic_fetch_add(&w->gen, 1);
    atomic_store(&w->on, on);
    pthread_mutex_unlock(&w->mu);
}

/* The writer's connection to path, and the identity of the file it has. */
static int open_conn(cache_writer *w, char *why, size_t len)
{
    struct stat before, after;
    if (stat(w->path, &before) != 0 || !(w->db = cache_open(w->path, w->cfg.max_rows))) {
        snprintf(why, len, "cache: %s: the writer cannot open it", w->path);
        return -1;
    }
    cache_limit_bytes(w->db, w->cfg.max_bytes);
    /* The same file before and after the open: it is the one opened. */
    if (stat(w->path, &after) != 0 || after.st_dev != before.st_dev ||
        after.st_ino != before.st_ino) {
        cache_close_moved(w->db);
        w->db = NULL;
        snprintf(why, len, "cache: %s: replaced while being opened", w->path);
        return -1;
    }
    w->dev = after.st_dev;
    w->ino = after.st_ino;
    w->size = after.st_size;
    /* The gauges' start: one count per open, never per scrape. */
    atomic_store(&w->g_rows, cache_count(w->db));
    atomic_store(&w->g_bytes, cache_stored_bytes(w->db));
    return 0;
}

/* Turns the cache off (writer thread, lock not held). */
static void turn_off(cache_writer *w, const char *reason)
{
    cache_close_moved(w->db);
    w->db = NULL;
    atomic_store(&w->g_rows, -1);
    atomic_store(&w->g_bytes, -1);
    set_state(w, 0, reason, 1);
    w->retry_ms = FIRST_RETRY_MS;
    w->next_check = clock_ms() + w->retry_ms;
    fprintf(stderr, "warning: cache off (answering without it; retrying): %s\n", reason);
}

/* While off: one try to turn on again. */
static void try_on(cache_writer *w)
{
    char warn[REASON_LEN] = "";
    int rebuilt = 0;
    if (cache_prepare(w->path, &rebuilt, warn, sizeof warn) == 0 &&
        open_conn(w, warn, sizeof warn) == 0) {
        set_state(w, 1, "", 1);
        w->next_check = clock_ms() + w->cfg.check_ms;
        if (rebuilt)
            fprintf(stderr, "warning: %s\n", warn);
        fprintf(stderr, "colimpact: cache on again: %s\n", w->path);
        return;
    }
    pthread_mutex_lock(&w->mu);
    snprintf(w->reason, sizeof w->reason, "%s", warn);
    pthread_mutex_unlock(&w->mu);
    w->retry_ms = w->retry_ms * 2 < CW_RETRY_MAX_MS ? w->retry_ms * 2 : CW_RETRY_MAX_MS;
    w->next_check = clock_ms() + w->retry_ms;
}

/* The file at path is no longer the one the connections have (what says
   how): a new one, or off. */
static void recover(cache_writer *w, int corrupt, const char *what)
{
    char warn[REASON_LEN] = "", off[2 * REASON_LEN];
    int rebuilt = 0;
    cache_close_moved(w->db);
    w->db = NULL;
    if (cache_recover(w->path, corrupt, &rebuilt, warn, sizeof warn) != 0 ||
        open_conn(w, warn, sizeof warn) != 0) {
        snprintf(off, sizeof off, "%s %s; %s", w->path, what, warn);
        turn_off(w, off);
        return;
    }
    set_state(w, 1, "", 1);
    w->next_check = clock_ms() + w->cfg.check_ms;
    fprintf(stderr, "warning: cache: %s %s while running; %s\n", w->path, what,
            rebuilt ? warn : "new cache created");
}

/* Writer thread, lock not held: the due check (report: what was reported). */
static void maintain(cache_writer *w, cache_failure report, const char *why)
{
    if (!atomic_load(&w->on)) {
        if (clock_ms() >= w->next_check)
            try_on(w);
        return;
    }
    w->next_check = clock_ms() + w->cfg.check_ms;
    char what[REASON_LEN + 64];
    if (report == CACHE_FAIL_CORRUPT) {
        snprintf(what, sizeof what, "is corrupt (%s)", why);
        recover(w, 1, what);
        return;
    }
    struct stat st;
    if (stat(w->path, &st) != 0) {
        snprintf(what, sizeof what, "was deleted (%s)", strerror(errno));
        recover(w, 0, what);
    } else if (st.st_dev != w->dev || st.st_ino != w->ino) {
        recover(w, 0, "was replaced");
    } else if (st.st_size < w->size) {
        snprintf(what, sizeof what, "was truncated (%lld bytes, %lld before)",
                 (long long)st.st_size, (long long)w->size);
        recover(w, 1, what);
    } else if (report == CACHE_FAIL_UNUSABLE) {
        snprintf(what, sizeof what, "%s: %s", w->path, why);
        turn_off(w, what);
    } else {
        w->size = st.st_size;
    }
}

void cw_report(cache_writer *w, unsigned long gen, cache_failure f, const char *why)
{
    if (!w || f == CACHE_FAIL_TRANSIENT)
        return;
    pthread_mutex_lock(&w->mu);
    if (gen == atomic_load(&w->gen) && atomic_load(&w->on) && w->report == CACHE_FAIL_TRANSIENT) {
        w->report = f;
        snprintf(w->report_why, sizeof w->report_why, "%s", why ? why : "");
        pthread_cond_signal(&w->wake);
    }
    pthread_mutex_unlock(&w->mu);
}

/* Commits the first n queued entries (lock not held); what a failure says
   about the file is reported as a worker's would be. */
static cache_rc commit_batch(cache_writer *w, cache_item *items, size_t n, char *why, size_t len)
{
    if (!items) {
        snprintf(why, len, "out of memory");
        return CACHE_ERR;
    }
    if (!w->db) {
        snprintf(why, len, "the cache is off");
        return CACHE_ERR;
    }
    cache_rc rc = cache_put_batch(w->db, items, n);
    if (rc != CACHE_OK) {
        snprintf(why, len, "%s", cache_last_error(w->db));
        cw_report(w, atomic_load(&w->gen), cache_failure_of(w->db), why);
    }
    return rc;
}

static void *writer_main(void *arg)
{
    cache_writer *w = arg;
    cache_item *items = malloc(w->cfg.batch_rows * sizeof *items);
    pthread_mutex_lock(&w->mu);
    for (;;) {
        size_t n = next_batch(w);
        if (n == 0 && w->stopping)
            break;
        if (check_due(w, clock_ms())) {
            cache_failure f = w->report;
            char why[REASON_LEN];
            snprintf(why, sizeof why, "%s", w->report_why);
            w->report = CACHE_FAIL_TRANSIENT;
            pthread_mutex_unlock(&w->mu);
            maintain(w, f, why);
            pthread_mutex_lock(&w->mu);
            n = w->count < w->cfg.batch_rows ? w->count : w->cfg.batch_rows;
        }
        if (n == 0)
            continue;
        for (size_t i = 0; i < n; i++) {
            entry *e = slot(w, i);
            if (items)
                items[i] = (cache_item){e->key, e->body, e->len};
        }
        pthread_mutex_unlock(&w->mu);

        char why[REASON_LEN] = "";
        cache_rc rc = commit_batch(w, items, n, why, sizeof why);

        pthread_mutex_lock(&w->mu);
        for (size_t i = 0; i < n; i++) {
            entry *e = slot(w, i);
            w->bytes -= strlen(e->key) + e->len;
            free(e->key);
            e->key = e->body = NULL;
        }
        w->head = (w->head + n) % w->cfg.queue_rows;
        w->count -= n;
        atomic_store(&w->pending, w->count);
        w->st.batches++;
        if (rc == CACHE_OK) {
            w->st.committed += n;
            long long added, bytes;
            cache_put_totals(w->db, &added, &bytes);
            if (atomic_load(&w->g_rows) >= 0)
                atomic_fetch_add(&w->g_rows, added);
            atomic_store(&w->g_bytes, bytes);
        } else {
            w->st.failed += n;
            double t = clock_ms();
            if (t - w->fail_logged >= LOG_EVERY_MS) {
                w->fail_logged = t;
                unsigned long long failed = w->st.failed;
                pthread_mutex_unlock(&w->mu);
                fprintf(stderr,
                        "colimpact: cache: a write of %zu answers failed (%llu lost so far): %s\n",
                        n, failed, why);
                pthread_mutex_lock(&w->mu);
            }
        }
        pthread_cond_broadcast(&w->idle);
    }
    pthread_cond_broadcast(&w->idle);
    pthread_mutex_unlock(&w->mu);
    free(items);
    return NULL;
}

static void free_writer(cache_writer *w)
{
    if (!w)
        return;
    free(w->ring);
    free(w->path);
    free(w);
}

/* A writer, its thread not started, its state off (NULL: out of memory). */
static cache_writer *new_writer(const char *path, const cw_config *cfg_in)
{
    cw_config cfg;
    cw_config_default(&cfg);
    if (cfg_in) {
        cfg.max_rows = cfg_in->max_rows;
        cfg.max_bytes = cfg_in->max_bytes;
        if (cfg_in->queue_rows > 0)
            cfg.queue_rows = cfg_in->queue_rows;
        if (cfg_in->queue_bytes > 0)
            cfg.queue_bytes = cfg_in->queue_bytes;
        if (cfg_in->batch_rows > 0)
            cfg.batch_rows = cfg_in->batch_rows;
        if (cfg_in->batch_ms >= 0)
            cfg.batch_ms = cfg_in->batch_ms;
        if (cfg_in->check_ms > 0)
            cfg.check_ms = cfg_in->check_ms;
    }
    cache_writer *w = calloc(1, sizeof *w);
    size_t plen = path ? strlen(path) : 0;
    if (!w || !path || !(w->ring = calloc(cfg.queue_rows, sizeof *w->ring)) ||
        !(w->path = malloc(plen + 1))) {
        free_writer(w);
        return NULL;
    }
    memcpy(w->path, path, plen + 1);
    w->cfg = cfg;
    atomic_init(&w->pending, 0);
    atomic_init(&w->on, 0);
    atomic_init(&w->gen, 1);
    atomic_init(&w->g_rows, -1);
    atomic_init(&w->g_bytes, -1);
    w->drop_logged = w->fail_logged = -LOG_EVERY_MS;
    w->retry_ms = FIRST_RETRY_MS;
    return w;
}

/* The writer as a connection's sink (cache.h): what cache_put and
   cache_get call, without cache.c knowing the writer. */
static cache_rc sink_submit(void *ctx, const char *key, const char *body, size_t len)
{
    return cw_submit(ctx, key, body, len);
}

static cache_rc sink_find(void *ctx, const char *key, char **body, size_t *len)
{
    return cw_find(ctx, key, body, len);
}

static void sink_report(void *ctx, unsigned long gen, int failure, const char *why)
{
    cw_report(ctx, gen, (cache_failure)failure, why);
}

static const cache_sink writer_sink = {sink_submit, sink_find, sink_report};

void cw_attach(cache_writer *w, cache_db *c)
{
    cache_use_sink(c, &writer_sink, w);
}

/* Starts w's thread; frees w and returns NULL when it cannot. */
static cache_writer *run_writer(cache_writer *w)
{
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC); /* batch_ms deadlines */
    pthread_mutex_init(&w->mu, NULL);
    pthread_cond_init(&w->wake, &ca);
    pthread_cond_init(&w->idle, NULL);
    pthread_condattr_destroy(&ca);
    if (pthread_create(&w->thread, NULL, writer_main, w) != 0) {
        cache_close(w->db);
        pthread_mutex_destroy(&w->mu);
        pthread_cond_destroy(&w->wake);
        pthread_cond_destroy(&w->idle);
        free_writer(w);
        return NULL;
    }
    return w;
}

cache_writer *cw_start(const char *path, const cw_config *cfg_in, char *err, size_t errlen)
{
    cache_writer *w = new_writer(path, cfg_in);
    char why[REASON_LEN];
    if (!w) {
        if (err)
            snprintf(err, errlen, path ? "out of memory" : "no database path");
        return NULL;
    }
    if (open_conn(w, why, sizeof why) != 0) {
        if (err)
            snprintf(err, errlen, "the writer cannot open %s", path);
        free_writer(w);
        return NULL;
    }
    atomic_store(&w->on, 1);
    w->next_check = clock_ms() + w->cfg.check_ms;
    if (!(w = run_writer(w)) && err)
        snprintf(err, errlen, "cannot start the writer thread");
    return w;
}

cache_writer *cw_start_off(const char *path, const cw_config *cfg, const char *reason)
{
    cache_writer *w = new_writer(path, cfg);
    if (!w)
        return NULL;
    snprintf(w->reason, sizeof w->reason, "%s", reason && *reason ? reason : "unusable");
    w->next_check = clock_ms() + w->retry_ms;
    return run_writer(w);
}

int cw_state(cache_writer *w, char *reason, size_t len)
{
    if (!w) {
        if (reason && len)
            snprintf(reason, len, "no cache");
        return 0;
    }
    if (atomic_load(&w->on)) {
        if (reason && len)
            reason[0] = '\0';
        return 1;
    }
    pthread_mutex_lock(&w->mu);
    int on = atomic_load(&w->on);
    if (reason && len)
        snprintf(reason, len, "%s", on ? "" : w->reason);
    pthread_mutex_unlock(&w->mu);
    return on;
}

cache_db *cw_connection(cache_writer *w, cache_db *cur)
{
    if (!w)
        return cur;
    if (!atomic_load(&w->on)) {
        cache_close_moved(cur);
        return NULL;
    }
    unsigned long gen = atomic_load(&w->gen);
    if (cur && cache_generation(cur) == gen)
        return cur;
    cache_close_moved(cur);
    cache_db *c = cache_open(w->path, w->cfg.max_rows);
    if (c) {
        cache_limit_bytes(c, w->cfg.max_bytes);
        cw_attach(w, c);
        cache_set_generation(c, gen);
    }
    return c;
}

void cw_flush(cache_writer *w)
{
    if (!w)
        return;
    pthread_mutex_lock(&w->mu);
    /* Entries leave the queue in order: those accepted so far are done when
       that many have been committed or failed. */
    unsigned long long target = w->st.accepted;
    while (w->st.committed + w->st.failed < target)
        pthread_cond_wait(&w->idle, &w->mu);
    pthread_mutex_unlock(&w->mu);
}

void cw_get_stats(cache_writer *w, cw_stats *out)
{
    memset(out, 0, sizeof *out);
    out->rows = out->bytes = -1;
    if (!w)
        return;
    pthread_mutex_lock(&w->mu);
    *out = w->st;
    out->queued = w->count;
    pthread_mutex_unlock(&w->mu);
    out->rows = atomic_load(&w->g_rows);
    out->bytes = atomic_load(&w->g_bytes);
}

void cw_stop(cache_writer *w)
{
    if (!w)
        return;
    pthread_mutex_lock(&w->mu);
    w->stopping = 1;
    size_t queued = w->count;
    pthread_cond_signal(&w->wake);
    pthread_mutex_unlock(&w->mu);
    if (queued > 0)
        fprintf(stderr, "colimpact: cache: committing %zu queued answers before exit\n", queued);
    pthread_join(w->thread, NULL); /* the writer empties the queue first */
    if (w->st.dropped || w->st.failed)
        fprintf(stderr,
                "colimpact: cache: writer stopped (%zu queued at the stop): %llu committed, %llu "
                "dropped (queue full), %llu lost to failed writes\n",
                queued, w->st.committed, w->st.dropped, w->st.failed);
    cache_close(w->db);
    pthread_mutex_destroy(&w->mu);
    pthread_cond_destroy(&w->wake);
    pthread_cond_destroy(&w->idle);
    free_writer(w);
}
