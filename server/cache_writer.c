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
 */
#include "cache_writer.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define LOG_EVERY_MS 1000.0 /* at most one drop (or failure) line a second */

typedef struct {
    uint64_t hash;
    char *key;  /* one allocation: key, NUL, body, NUL */
    char *body; /* points into key's allocation */
    size_t len;
    double t; /* when queued, CLOCK_MONOTONIC ms */
} entry;

struct cache_writer {
    cache_db *db; /* the writer thread's own connection */
    cw_config cfg;
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t wake; /* submitters -> writer */
    pthread_cond_t idle; /* writer -> cw_flush */
    entry *ring;
    size_t head, count, bytes; /* bytes: of the queued keys and bodies */
    atomic_size_t pending;     /* = count, readable without the lock */
    int stopping;
    int dropping;       /* inside a burst of drops (reset by an accepted put) */
    double drop_logged; /* ms of the last drop line */
    double fail_logged;
    cw_stats st;
};

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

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
        double t = now_ms();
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
    e->t = now_ms();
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

/* Waits (lock held) until a batch is due: batch_rows queued, batch_ms past
   the oldest, or stopping.  Returns its size, 0 when stopped and empty. */
static size_t next_batch(cache_writer *w)
{
    while (w->count == 0 && !w->stopping)
        pthread_cond_wait(&w->wake, &w->mu);
    while (w->count > 0 && w->count < w->cfg.batch_rows && !w->stopping) {
        double due = slot(w, 0)->t + w->cfg.batch_ms, t = now_ms();
        if (t >= due)
            break;
        struct timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        long long ns = (long long)ts.tv_nsec + (long long)((due - t) * 1e6) + 1;
        ts.tv_sec += (time_t)(ns / 1000000000LL);
        ts.tv_nsec = (long)(ns % 1000000000LL);
        pthread_cond_timedwait(&w->wake, &w->mu, &ts);
    }
    return w->count < w->cfg.batch_rows ? w->count : w->cfg.batch_rows;
}

static void *writer_main(void *arg)
{
    cache_writer *w = arg;
    cache_item *items = malloc(w->cfg.batch_rows * sizeof *items);
    pthread_mutex_lock(&w->mu);
    for (;;) {
        size_t n = next_batch(w);
        if (n == 0)
            break;
        for (size_t i = 0; i < n; i++) {
            entry *e = slot(w, i);
            if (items)
                items[i] = (cache_item){e->key, e->body, e->len};
        }
        pthread_mutex_unlock(&w->mu);

        cache_rc rc = items ? cache_put_batch(w->db, items, n) : CACHE_ERR;
        char why[512] = "";
        if (rc != CACHE_OK)
            snprintf(why, sizeof why, "%s", items ? cache_last_error(w->db) : "out of memory");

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
        } else {
            w->st.failed += n;
            double t = now_ms();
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

cache_writer *cw_start(const char *path, const cw_config *cfg_in, char *err, size_t errlen)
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
    }
    cache_writer *w = calloc(1, sizeof *w);
    if (!w || !(w->ring = calloc(cfg.queue_rows, sizeof *w->ring))) {
        if (err)
            snprintf(err, errlen, "out of memory");
        free(w);
        return NULL;
    }
    w->cfg = cfg;
    atomic_init(&w->pending, 0);
    w->drop_logged = w->fail_logged = -LOG_EVERY_MS;
    if (!(w->db = cache_open(path, cfg.max_rows))) {
        if (err)
            snprintf(err, errlen, "the writer cannot open %s", path ? path : "(null)");
        free(w->ring);
        free(w);
        return NULL;
    }
    cache_limit_bytes(w->db, cfg.max_bytes);
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC); /* batch_ms deadlines */
    pthread_mutex_init(&w->mu, NULL);
    pthread_cond_init(&w->wake, &ca);
    pthread_cond_init(&w->idle, NULL);
    pthread_condattr_destroy(&ca);
    if (pthread_create(&w->thread, NULL, writer_main, w) != 0) {
        if (err)
            snprintf(err, errlen, "cannot start the writer thread");
        cache_close(w->db);
        pthread_mutex_destroy(&w->mu);
        pthread_cond_destroy(&w->wake);
        pthread_cond_destroy(&w->idle);
        free(w->ring);
        free(w);
        return NULL;
    }
    return w;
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
    if (!w)
        return;
    pthread_mutex_lock(&w->mu);
    *out = w->st;
    out->queued = w->count;
    pthread_mutex_unlock(&w->mu);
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
    free(w->ring);
    free(w);
}
