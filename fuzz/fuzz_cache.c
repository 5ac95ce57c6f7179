/*
 * fuzz_cache.c - libFuzzer harness of the result cache (cache.h) and its
 * codec (cache_codec.h).
 *
 * Each input gets a new database in a private temporary directory (under
 * /dev/shm when there is one, else $TMPDIR or /tmp), removed after it.  The
 * input is read as
 *
 *   byte 0        max_rows = 1 + b % 16 (0xff: the file mode, prepare_file)
 *   byte 1        bit 0: a byte bound, 256 + 64 * (b >> 1) bytes
 *   then ops      at most FUZZ_CACHE_OPS, each an opcode byte and its operands
 *
 * against a model of what the table must hold: for each of a few keys the
 * body last put, in the order of the puts.  The checks: every get of a key
 * returns the body of its last put, byte for byte, or (only when an
 * eviction may have happened) misses; the rows kept are always the newest
 * ones (a key put after one that is found is found); count and
 * stored_bytes stay within the bounds; reopening the connection loses
 * nothing.  Then the codec: whatever a slice of the input is, encoding and
 * decoding gives it back, and decoding it as a stored value (damaged zstd
 * frame, unknown encoding) fails cleanly or gives a NUL-terminated body.
 */
#include "fuzz.h"
#include "cache.h"
#include "cache_codec.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FUZZ_CACHE_OPS  64
#define FUZZ_CACHE_KEYS 8

static char dir[256]; /* the temporary directory of this process */

/* The keys: short, empty, long, with quotes and non-ASCII bytes. */
static char long_key[600];
static const char *keys[FUZZ_CACHE_KEYS] = {
    "a", "", "{\"request\":\"solve\"}", NULL /* long_key */, "k\xc3\xa9y", "b", "a ", "A"};

static void remove_dir(void)
{
    rmdir(dir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init_once();
    const char *base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR");
    if (!base || !*base)
        base = "/tmp";
    snprintf(dir, sizeof dir, "%s/colimpact-fuzz-XXXXXX", base);
    if (!mkdtemp(dir))
        fuzz_fail("mkdtemp %s failed", dir);
    atexit(remove_dir);
    memset(long_key, 'x', sizeof long_key - 1);
    long_key[sizeof long_key - 1] = '\0';
    keys[3] = long_key;
    return 0;
}

typedef struct {
    const uint8_t *p;
    size_t n;
} reader;

static int take(reader *r, uint8_t *b)
{
    if (r->n == 0)
        return 0;
    *b = *r->p++;
    r->n--;
    return 1;
}

/* What the table must hold. */
typedef struct {
    char *body[FUZZ_CACHE_KEYS]; /* last put, NULL when never put */
    size_t len[FUZZ_CACHE_KEYS];
    long order[FUZZ_CACHE_KEYS]; /* number of the last put, 0 never */
    long puts;                   /* puts so far (replacements too) */
    long max_rows;
    long long max_bytes;
} model;

static void model_put(model *m, int k, const char *body, size_t len)
{
    free(m->body[k]);
    m->body[k] = malloc(len + 1);
    if (!m->body[k])
        fuzz_fail("out of memory");
    memcpy(m->body[k], body, len);
    m->body[k][len] = '\0';
    m->len[k] = len;
    m->order[k] = ++m->puts;
}

/* An eviction may have happened: more puts than rows, or a byte bound. */
static int may_evict(const model *m)
{
    return m->puts > m->max_rows || m->max_bytes > 0;
}

/* 1 found (body checked), 0 missed (allowed only when may_evict). */
static int check_get(cache_db *db, const model *m, int k)
{
    char *got = NULL;
    size_t n = 0;
    cache_rc rc = cache_get(db, keys[k], &got, &n);
    if (rc == CACHE_ERR)
        fuzz_fail("get key %d: %s", k, cache_last_error(db));
    if (rc == CACHE_MISS) {
        if (got)
            fuzz_fail("get key %d: a miss with a body", k);
        if (m->body[k] && !may_evict(m))
            fuzz_fail("get key %d: missed after a put, no eviction possible", k);
        return 0;
    }
    if (rc != CACHE_OK || !got)
        fuzz_fail("get key %d: rc %d", k, (int)rc);
    if (!m->body[k])
        fuzz_fail("get key %d: found, never put", k);
    if (n != m->len[k] || memcmp(got, m->body[k], n) != 0 || got[n] != '\0')
        fuzz_fail("get key %d: %zu bytes, %zu put, or not the same", k, n, m->len[k]);
    free(got);
    return 1;
}

/* Every key: found ones are the newest puts; count and bytes in bounds. */
static void check_all(cache_db *db, const model *m)
{
    long newest_missing = 0, oldest_found = 0, found = 0, put = 0;
    for (int k = 0; k < FUZZ_CACHE_KEYS; k++) {
        int f = check_get(db, m, k);
        if (!m->body[k])
            continue;
        put++;
        if (f) {
            found++;
            if (!oldest_found || m->order[k] < oldest_found)
                oldest_found = m->order[k];
        } else if (m->order[k] > newest_missing)
            newest_missing = m->order[k];
    }
    if (oldest_found && newest_missing > oldest_found)
        fuzz_fail("put %ld evicted while the older put %ld is kept", newest_missing, oldest_found);
    long count = cache_count(db);
    if (count != found)
        fuzz_fail("count %ld, %ld keys found (%ld put)", count, found, put);
    if (count > m->max_rows)
        fuzz_fail("count %ld over max_rows %ld", count, m->max_rows);
    long long bytes = cache_stored_bytes(db);
    if (bytes < 0 || (m->max_bytes > 0 && bytes > m->max_bytes))
        fuzz_fail("stored bytes %lld (bound %lld)", bytes, m->max_bytes);
    if (count == 0 && bytes != 0)
        fuzz_fail("stored bytes %lld in an empty table", bytes);
}

static cache_db *open_conn(const char *path, const model *m)
{
    cache_db *db = cache_open(path, m->max_rows);
    if (!db)
        fuzz_fail("cache_open %s failed", path);
    if (m->max_bytes > 0)
        cache_limit_bytes(db, m->max_bytes);
    return db;
}

static void codec_round_trip(cc_codec *cc, const char *body, size_t len)
{
    int enc = -1;
    void *frame = NULL;
    size_t frame_len = 0;
    if (cc_encode(cc, body, len, &enc, &frame, &frame_len) != 0)
        fuzz_fail("cc_encode of %zu bytes failed", len);
    if (enc == CC_RAW) {
        if (frame)
            fuzz_fail("cc_encode: raw with a frame");
        return;
    }
    if (enc != CC_ZSTD || !frame)
        fuzz_fail("cc_encode: encoding %d", enc);
    if (frame_len + len / 16 > len)
        fuzz_fail("cc_encode: %zu bytes to %zu, saving less than 1/16", len, frame_len);
    char *back = NULL;
    size_t n = 0;
    if (cc_decode(cc, enc, frame, frame_len, &back, &n) != 0)
        fuzz_fail("cc_decode of its own frame failed");
    if (n != len || memcmp(back, body, len) != 0 || back[n] != '\0')
        fuzz_fail("cc_decode: %zu bytes back for %zu", n, len);
    free(back);
    free(frame);
}

static void codec_decode_any(cc_codec *cc, int enc, const uint8_t *data, size_t size)
{
    char *body = NULL;
    size_t n = 0;
    if (cc_decode(cc, enc, data, size, &body, &n) != 0) {
        if (body)
            fuzz_fail("cc_decode failed with a body");
        return;
    }
    if (!body || body[n] != '\0' || n > CC_MAX_DECODE)
        fuzz_fail("cc_decode: %zu bytes, not NUL-terminated", n);
    if (enc == CC_RAW && (n != size || memcmp(body, data, size) != 0))
        fuzz_fail("cc_decode raw: not the bytes given");
    free(body);
}

static void remove_db(const char *path)
{
    const char *suffix[3] = {"", "-wal", "-shm"};
    char p[320];
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s%s", path, suffix[i]);
        unlink(p);
    }
}

/* Byte 0 = 0xff: the rest is written as the database file (a damaged,
   foreign or valid one); cache_prepare must leave a usable cache there
   (kept or rebuilt), which then stores and finds a row. */
static void prepare_file(const char *path, const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0)
        fuzz_fail("cannot write %s", path);
    int rebuilt = -1;
    char warn[512] = "";
    if (cache_prepare(path, &rebuilt, warn, sizeof warn) != 0)
        fuzz_fail("cache_prepare on a bad file failed: %s", warn);
    if (rebuilt != 0 && rebuilt != 1)
        fuzz_fail("cache_prepare: rebuilt = %d", rebuilt);
    cache_db *db = cache_open(path, 100);
    if (!db)
        fuzz_fail("cache_open after cache_prepare failed (rebuilt %d)", rebuilt);
    char *got = NULL;
    size_t n = 0;
    if (cache_put(db, "fuzz", "{}", 2) != CACHE_OK)
        fuzz_fail("put after prepare (rebuilt %d): %s", rebuilt, cache_last_error(db));
    if (cache_get(db, "fuzz", &got, &n) != CACHE_OK || n != 2 || memcmp(got, "{}", 2) != 0)
        fuzz_fail("get after prepare (rebuilt %d): %s", rebuilt, cache_last_error(db));
    free(got);
    cache_count(db);
    cache_close(db);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 0 && data[0] == 0xff) {
        char path[320], aside[340];
        snprintf(path, sizeof path, "%s/file.db", dir);
        snprintf(aside, sizeof aside, "%s.corrupt", path);
        prepare_file(path, data + 1, size - 1);
        remove_db(path);
        remove_db(aside);
        return 0;
    }
    reader r = {data, size};
    uint8_t b0 = 0, b1 = 0;
    take(&r, &b0);
    take(&r, &b1);
    model m;
    memset(&m, 0, sizeof m);
    m.max_rows = 1 + b0 % 16;
    m.max_bytes = (b1 & 1) ? 256 + 64 * (long long)(b1 >> 1) : 0;

    char path[320];
    snprintf(path, sizeof path, "%s/cache.db", dir);
    remove_db(path);
    int rebuilt = -1;
    char warn[512] = "";
    if (cache_prepare(path, &rebuilt, warn, sizeof warn) != 0 || rebuilt != 0)
        fuzz_fail("cache_prepare on a new file: %s", warn);
    cache_db *db = open_conn(path, &m);
    cc_codec *cc = cc_new();
    if (!cc)
        fuzz_fail("cc_new failed");

    uint8_t op, a, c, len;
    size_t n;
    char buf[16384];
    for (int i = 0; i < FUZZ_CACHE_OPS && take(&r, &op); i++) {
        switch (op % 8) {
        case 0: /* put key a, the next len bytes */
        case 1: /* put key a, len * 64 bytes of a pattern of 4 (compressible) */
            if (!take(&r, &a) || !take(&r, &len))
                break;
            if (op % 8 == 0) {
                n = len < r.n ? len : r.n;
                memcpy(buf, r.p, n);
                r.p += n;
                r.n -= n;
            } else {
                n = (size_t)len * 64;
                uint8_t pat[4] = {'{', '"', 'x', '}'};
                for (int j = 0; j < 4; j++)
                    take(&r, &pat[j]);
                for (size_t j = 0; j < n; j++)
                    buf[j] = (char)pat[j % 4];
            }
            if (cache_put(db, keys[a % FUZZ_CACHE_KEYS], buf, n) != CACHE_OK)
                fuzz_fail("put: %s", cache_last_error(db));
            model_put(&m, a % FUZZ_CACHE_KEYS, buf, n);
            break;
        case 2: /* get key a */
            if (take(&r, &a))
                check_get(db, &m, a % FUZZ_CACHE_KEYS);
            break;
        case 3: /* check every key, the count and the bytes */
            check_all(db, &m);
            break;
        case 4: { /* a batch of two: keys a, c, bodies of len bytes each */
            if (!take(&r, &a) || !take(&r, &c) || !take(&r, &len))
                break;
            size_t n2 = len < r.n ? len : r.n;
            cache_item it[2] = {{keys[a % FUZZ_CACHE_KEYS], (const char *)r.p, n2},
                                {keys[c % FUZZ_CACHE_KEYS], (const char *)r.p, n2 / 2}};
            if (cache_put_batch(db, it, 2) != CACHE_OK)
                fuzz_fail("put_batch: %s", cache_last_error(db));
            model_put(&m, a % FUZZ_CACHE_KEYS, it[0].body, it[0].len);
            model_put(&m, c % FUZZ_CACHE_KEYS, it[1].body, it[1].len);
            r.p += n2;
            r.n -= n2;
            break;
        }
        case 5: /* reopen the connection */
            cache_close(db);
            db = open_conn(path, &m);
            break;
        case 6: /* prepare again: an existing, valid file is kept */
            cache_close(db);
            if (cache_prepare(path, &rebuilt, warn, sizeof warn) != 0 || rebuilt != 0)
                fuzz_fail("cache_prepare on its own file: %s", warn);
            db = open_conn(path, &m);
            break;
        case 7: /* codec round trip on the next len bytes */
            if (!take(&r, &len))
                break;
            n = len < r.n ? len : r.n;
            codec_round_trip(cc, (const char *)r.p, n);
            r.p += n;
            r.n -= n;
            break;
        }
    }
    check_all(db, &m);
    cache_close(db);
    remove_db(path);
    for (int k = 0; k < FUZZ_CACHE_KEYS; k++)
        free(m.body[k]);

    /* The codec on the whole input: round trip, and as a stored value. */
    codec_round_trip(cc, (const char *)data, size);
    codec_decode_any(cc, CC_ZSTD, data, size);
    codec_decode_any(cc, CC_RAW, data, size);
    codec_decode_any(cc, size ? data[0] % 4 : 2, data + (size > 0), size - (size > 0));
    cc_free(cc);
    return 0;
}
