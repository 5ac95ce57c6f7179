/*
 * cache_codec.h - how the result cache stores a body: raw, or compressed
 * with zstd level 1 (cache.c keeps the encoding of each row beside it).
 *
 * Level 1 because a default-history answer (about 47 KB of JSON) shrinks
 * to about 19.5 KB in some 0.1 ms, and decompresses in less: the bytes per
 * row halve at no cost a hit can see.  A body that compression does not
 * shrink (the small answers of "history":0 rarely do by much) is stored raw.
 *
 * A codec holds the zstd contexts of one thread (reused between calls: a
 * fresh context per call costs more than a small body's compression).
 * Not thread-safe: one codec per connection.
 */
#ifndef COLIMPACT_CACHE_CODEC_H
#define COLIMPACT_CACHE_CODEC_H

#include <stddef.h>

/* The encodings, as stored in the enc column (never renumber). */
enum { CC_RAW = 0, CC_ZSTD = 1 };

#define CC_LEVEL      1                      /* zstd level of stored bodies */
#define CC_MAX_DECODE (256u * 1024u * 1024u) /* largest body a row may decode to, bytes */

typedef struct cc_codec cc_codec;

/* A codec (NULL if out of memory); release with cc_free (safe on NULL). */
cc_codec *cc_new(void);
void cc_free(cc_codec *cc);

/* Encodes body[0..len): on 0, *enc is CC_ZSTD with *out a malloc'd frame of
   *out_len bytes (caller frees), or CC_RAW with *out NULL (store body
   itself: compression would not save at least 1/16 of it).  -1 when out of
   memory or zstd fails (then nothing is allocated). */
int cc_encode(cc_codec *cc, const char *body, size_t len, int *enc, void **out, size_t *out_len);

/* Decodes a stored value of encoding enc: *body is malloc'd (caller frees),
   *len bytes plus a terminating NUL.  -1 on an unknown encoding, a frame
   that is damaged, does not say its size or says more than CC_MAX_DECODE,
   or out of memory (then *body is NULL). */
int cc_decode(cc_codec *cc, int enc, const void *data, size_t n, char **body, size_t *len);

#endif
