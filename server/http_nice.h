/*
 * http_nice.h - what the HTTP transport adds to an answer beside the
 * handler's body: gzip when the client accepts it (Accept-Encoding, with
 * q-values), the entity tag of a cached answer and the If-None-Match test
 * that turns a GET into a 304, and the opt-in CORS origins.  Pure
 * functions over strings (and zlib), so the rules are tested without a
 * server; http.c applies them.
 */
#ifndef COLIMPACT_HTTP_NICE_H
#define COLIMPACT_HTTP_NICE_H

#include <stddef.h>

/* Answers below this many bytes are sent plain: gzip saves too little. */
#define HN_GZIP_MIN 1024

/* zlib's level: 1 costs a third of 6's time for 2% more bytes on a solve
   answer (README, The HTTP service: gzip). */
#define HN_GZIP_LEVEL 1

/* An entity tag as sent: the quotes, 16 hex digits, "-gzip", NUL. */
#define HN_ETAG_MAX 32

/* Whether an Accept-Encoding value (NULL: none sent) accepts gzip: gzip
   (or x-gzip) with q > 0, or, gzip not named, "*" with q > 0.  A missing
   header, "identity" alone, "gzip;q=0" and "*;q=0" do not. */
int hn_accepts_gzip(const char *accept_encoding);

/* in[0..n) compressed with zlib's deflate in the gzip format (HN_GZIP_LEVEL):
   0 with *out (malloc'd) and *out_len, or -1 (out of memory, zlib
   failure) with nothing allocated. */
int hn_gzip(const char *in, size_t n, char **out, size_t *out_len);

/* The strong entity tag of an answer whose hash is h (note.h), written to
   out: "\"<16 hex digits>\"", with "-gzip" inside the quotes for its
   gzip-coded form (another representation, so another strong tag). */
void hn_etag(unsigned long long h, int gzip, char out[HN_ETAG_MAX]);

/* Whether an If-None-Match value lists etag (a strong tag as hn_etag
   writes it) by the weak comparison (RFC 9110 8.8.3.2: W/ ignored), or
   is "*".  A malformed list matches nothing. */
int hn_none_match(const char *if_none_match, const char *etag);

/* Whether origin (a request's Origin header; NULL: none) is one of the
   comma-separated list's: 0 no, 1 listed (ASCII case ignored), 2 the list
   has "*" (any origin).  The literal origin "null" never matches a named
   entry. */
int hn_origin_match(const char *list, const char *origin);

/* Whether a --cors-origin value is a comma-separated list of "*" and
   origins (scheme "://" host [":" port], no path, no whitespace inside,
   not "null"): 1 yes, 0 no. */
int hn_origin_list_ok(const char *list);

#endif
