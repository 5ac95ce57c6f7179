/*
 * http_nice.c - gzip, entity tags and CORS origins (http_nice.h).
 */
#include "http_nice.h"

#include "http_strict.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

static int is_ows(int c)
{
    return c == ' ' || c == '\t';
}

/* s[0..n) without the whitespace around it. */
static const char *trim(const char *s, size_t *n)
{
    while (*n > 0 && is_ows((unsigned char)*s)) {
        s++;
        (*n)--;
    }
    while (*n > 0 && is_ows((unsigned char)s[*n - 1]))
        (*n)--;
    return s;
}

/* A qvalue (RFC 9110 12.4.2) in thousandths, or -1 when malformed. */
static int qvalue(const char *s, size_t n)
{
    if (n == 0 || (s[0] != '0' && s[0] != '1') || (n > 1 && (s[1] != '.' || n > 5)))
        return -1;
    int q = (s[0] - '0') * 1000, scale = 100;
    for (size_t i = 2; i < n; i++, scale /= 10) {
        if (s[i] < '0' || s[i] > '9')
            return -1;
        q += (s[i] - '0') * scale;
    }
    return q > 1000 ? -1 : q;
}

/* The q of one Accept-Encoding element's parameters p[0..n) (";q=0.5"):
   1000 when none is given, -1 when malformed. */
static int element_q(const char *p, size_t n)
{
    int q = 1000;
    while (n > 0) {
        const char *semi = memchr(p + 1, ';', n - 1);
        size_t len = semi ? (size_t)(semi - p) : n;
        size_t plen = len - 1;
        const char *par = trim(p + 1, &plen);
        if (plen >= 2 && hs_lower((unsigned char)par[0]) == 'q' && par[1] == '=')
            q = qvalue(par + 2, plen - 2); /* another parameter is ignored */
        p += len;
        n -= len;
    }
    return q;
}

int hn_accepts_gzip(const char *ae)
{
    int gzip_q = -1, star_q = -1;
    for (const char *p = ae; p && *p;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        const char *semi = memchr(p, ';', len);
        size_t nlen = semi ? (size_t)(semi - p) : len;
        const char *name = trim(p, &nlen);
        int q = semi ? element_q(semi, len - (size_t)(semi - p)) : 1000;
        if (hs_eq_nocase(name, nlen, "gzip") || hs_eq_nocase(name, nlen, "x-gzip"))
            gzip_q = q < 0 ? 0 : q;
        else if (hs_eq_nocase(name, nlen, "*"))
            star_q = q < 0 ? 0 : q;
        p += len + (comma ? 1 : 0);
    }
    return gzip_q >= 0 ? gzip_q > 0 : star_q > 0;
}

int hn_gzip(const char *in, size_t n, char **out, size_t *out_len)
{
    z_stream z;
    memset(&z, 0, sizeof z);
    /* 15 + 16: a 32 KiB window with the gzip header and trailer */
    if (n > (size_t)UINT32_MAX ||
        deflateInit2(&z, HN_GZIP_LEVEL, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        return -1;
    uLong cap = deflateBound(&z, (uLong)n) + 32; /* the bound is zlib's own header's */
    char *buf = malloc(cap);
    if (!buf) {
        deflateEnd(&z);
        return -1;
    }
    z.next_in = (Bytef *)(uintptr_t)in;
    z.avail_in = (uInt)n;
    z.next_out = (Bytef *)buf;
    z.avail_out = (uInt)cap;
    int rc = deflate(&z, Z_FINISH);
    size_t len = (size_t)z.total_out;
    deflateEnd(&z);
    if (rc != Z_STREAM_END) {
        free(buf);
        return -1;
    }
    *out = buf;
    *out_len = len;
    return 0;
}

void hn_etag(unsigned long long h, int gzip, char out[HN_ETAG_MAX])
{
    snprintf(out, HN_ETAG_MAX, "\"%016llx%s\"", h, gzip ? "-gzip" : "");
}

/* One entity-tag at *p (after whitespace): W/ then a quoted opaque tag.
   Its quoted part in [*s, *s + *n), *p past it; 0, or -1 when malformed. */
static int next_tag(const char **p, const char **s, size_t *n)
{
    const char *q = *p;
    if (q[0] == 'W' && q[1] == '/')
        q += 2;
    if (*q != '"')
        return -1;
    const char *end = strchr(q + 1, '"');
    if (!end)
        return -1;
    *s = q;
    *n = (size_t)(end + 1 - q);
    *p = end + 1;
    return 0;
}

int hn_none_match(const char *inm, const char *etag)
{
    const char *p = inm;
    if (!p || !etag)
        return 0;
    while (is_ows((unsigned char)*p))
        p++;
    if (*p == '*') {
        p++;
        while (is_ows((unsigned char)*p))
            p++;
        return *p == '\0';
    }
    size_t en = strlen(etag);
    for (;;) {
        while (is_ows((unsigned char)*p) || *p == ',')
            p++;
        if (!*p)
            return 0;
        const char *s;
        size_t n;
        if (next_tag(&p, &s, &n) < 0)
            return 0;
        if (n == en && memcmp(s, etag, n) == 0)
            return 1;
        while (is_ows((unsigned char)*p))
            p++;
        if (*p && *p != ',')
            return 0;
    }
}

int hn_origin_match(const char *list, const char *origin)
{
    int named = 0, star = 0;
    if (!origin || !*origin)
        return 0;
    size_t on = strlen(origin);
    for (const char *p = list; p && *p;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        const char *s = trim(p, &len);
        if (len == 1 && s[0] == '*')
            star = 1;
        else if (len == on && len > 0) {
            char buf[256];
            if (len < sizeof buf) {
                memcpy(buf, s, len);
                buf[len] = '\0';
                named |= hs_eq_nocase(origin, on, buf);
            }
        }
        p = comma ? comma + 1 : p + strlen(p);
    }
    if (named && !hs_eq_nocase(origin, on, "null"))
        return 1;
    return star ? 2 : 0;
}

/* One origin of a --cors-origin list: "*" or scheme://host[:port]. */
static int origin_ok(const char *s, size_t n)
{
    if (n == 1 && s[0] == '*')
        return 1;
    if (n == 0 || n >= 256 || hs_eq_nocase(s, n, "null"))
        return 0;
    const char *sep = NULL;
    for (size_t i = 0; i + 2 < n; i++)
        if (s[i] == ':' && s[i + 1] == '/' && s[i + 2] == '/') {
            sep = s + i;
            break;
        }
    if (!sep || sep == s || sep + 3 == s + n)
        return 0;
    for (const char *c = sep + 3; c < s + n; c++)
        if (*c == '/' || *c == '?' || *c == '#' || *c == '@' || (unsigned char)*c <= ' ' ||
            (unsigned char)*c >= 0x7f)
            return 0;
    for (const char *c = s; c < sep; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
              *c == '+' || *c == '-' || *c == '.'))
            return 0;
    return 1;
}

int hn_origin_list_ok(const char *list)
{
    if (!list || !*list)
        return 0;
    for (const char *p = list;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        const char *s = trim(p, &len);
        if (!origin_ok(s, len))
            return 0;
        if (!comma)
            return 1;
        p = comma + 1;
    }
}
