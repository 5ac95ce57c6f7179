/*
 * cache_codec.c - zstd level 1 for the cache's bodies (see cache_codec.h).
 */
#include "cache_codec.h"

#include <stdlib.h>
#include <string.h>
#include <zstd.h>

struct cc_codec {
    ZSTD_CCtx *cctx; /* made on the first encode: readers never need one */
    ZSTD_DCtx *dctx; /* made on the first decode */
};

cc_codec *cc_new(void)
{
    return calloc(1, sizeof(cc_codec));
}

void cc_free(cc_codec *cc)
{
    if (!cc)
        return;
    ZSTD_freeCCtx(cc->cctx);
    ZSTD_freeDCtx(cc->dctx);
    free(cc);
}

int cc_encode(cc_codec *cc, const char *body, size_t len, int *enc, void **out, size_t *out_len)
{
    *enc = CC_RAW;
    *out = NULL;
    *out_len = 0;
    if (len < 64) /* nothing to gain below a zstd frame's overhead */
        return 0;
    if (!cc->cctx && !(cc->cctx = ZSTD_createCCtx()))
        return -1;
    size_t cap = ZSTD_compressBound(len);
    void *buf = malloc(cap);
    if (!buf)
        return -1;
    /* ZSTD_compressCCtx writes the content size into the frame header, which
       cc_decode needs. */
    size_t n = ZSTD_compressCCtx(cc->cctx, buf, cap, body, len, CC_LEVEL);
    if (ZSTD_isError(n)) {
        free(buf);
        return -1;
    }
    if (n > len - len / 16) { /* not worth a decompression on every hit */
        free(buf);
        return 0;
    }
    void *fit = realloc(buf, n); /* the frame lives in the queue until committed */
    *out = fit ? fit : buf;
    *out_len = n;
    *enc = CC_ZSTD;
    return 0;
}

int cc_decode(cc_codec *cc, int enc, const void *data, size_t n, char **body, size_t *len)
{
    *body = NULL;
    *len = 0;
    if (enc == CC_RAW) {
        char *copy = malloc(n + 1);
        if (!copy)
            return -1;
        if (n > 0)
            memcpy(copy, data, n);
        copy[n] = '\0';
        *body = copy;
        *len = n;
        return 0;
    }
    if (enc != CC_ZSTD || !data)
        return -1;
    unsigned long long size = ZSTD_getFrameContentSize(data, n);
    if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN || size > CC_MAX_DECODE)
        return -1;
    if (!cc->dctx && !(cc->dctx = ZSTD_createDCtx()))
        return -1;
    char *out = malloc((size_t)size + 1);
    if (!out)
        return -1;
    size_t got = ZSTD_decompressDCtx(cc->dctx, out, (size_t)size, data, n);
    if (ZSTD_isError(got) || got != size) {
        free(out);
        return -1;
    }
    out[got] = '\0';
    *body = out;
    *len = got;
    return 0;
}
