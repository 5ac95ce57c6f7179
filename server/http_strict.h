/*
 * http_strict.h - what the HTTP transport refuses before routing a request:
 * ambiguous framing (the request-smuggling cases), a request target with a
 * NUL, a control byte or a non-ASCII byte, a missing or repeated Host, and a
 * POST body that is not declared JSON (the browser "simple request" case).
 * Pure functions over the header lines, so the rules are tested without a
 * server; http.c feeds them libmicrohttpd's view of the request.
 */
#ifndef COLIMPACT_HTTP_STRICT_H
#define COLIMPACT_HTTP_STRICT_H

#include <stddef.h>

/* The headers that decide framing, Host and media type, counted over every
 * header line of one request (a repeated header is a line of its own).  The
 * pointers are the caller's strings and must outlive the checks. */
typedef struct {
    int n_content_length;
    int n_transfer_encoding;
    int n_host;
    int n_content_type;
    const char *transfer_encoding; /* the first line's value */
    const char *content_type;      /* the first line's value */
    const char *bad_name;          /* the first name that is not a token, or NULL */
} hs_headers;

/* A refusal: status 0 means none.  code, field and message are the JSON
 * error's; close asks for Connection: close (the framing is not trusted, so
 * nothing after this request on the connection can be read safely). */
typedef struct {
    int status;
    int close;
    const char *code;
    char field[64];
    char message[200];
} hs_refusal;

/* Count one header line (name and value as the HTTP library split them). */
void hs_headers_add(hs_headers *h, const char *name, const char *value);

/* Framing and Host, in this order: a header name with whitespace or another
 * non-token byte (RFC 9112 5.1: "Name : v" must be refused), Content-Length
 * twice, Transfer-Encoding twice, both together, Transfer-Encoding in
 * HTTP/1.0, a coding other than chunked (501), a value other than exactly
 * "chunked" (any case: the only one the library frames), then Host missing
 * in HTTP/1.1 or repeated.  http10: the request line said HTTP/1.0.
 * Returns 1 and fills *out when refused (400 bad_request or 501
 * not_implemented, field the header's name, close set), else 0. */
int hs_check_headers(const hs_headers *h, int http10, hs_refusal *out);

/* The request target as received (before percent-decoding), len bytes:
 * refused (400 bad_request, field "path", close set) when it holds a byte
 * below 0x21, 0x7f or above, or an encoded NUL (%00) in the path or the
 * query.  Returns 1 when refused, else 0. */
int hs_check_target(const char *raw, size_t len, hs_refusal *out);

/* Fill *out with the refusal of a request target that holds a raw NUL byte
 * (the caller finds it: the library's string of the target ends there). */
void hs_refuse_nul_target(hs_refusal *out);

/* Whether a Content-Type value names JSON: application/json or
 * application/<anything>+json, any case, with parameters, of which a
 * charset must be utf-8 (RFC 8259 JSON is UTF-8). */
int hs_is_json_type(const char *content_type);

/* The body's media type for a POST endpoint: exactly one Content-Type line
 * and it names JSON (hs_is_json_type).  A missing one is refused too: a
 * browser sends a body without Content-Type, text/plain, form-urlencoded
 * or multipart without asking the server first (no CORS preflight), so
 * only a JSON type proves the sender could not be any web page.  Returns
 * 1 and fills *out (415 unsupported_media_type, field "Content-Type", the
 * connection kept) when refused, else 0. */
int hs_check_media(const hs_headers *h, hs_refusal *out);

/* c in lower case, ASCII only (the locale must not change what a header
   name or token matches). */
int hs_lower(int c);
/* 1 when the n bytes at a equal the string b, ASCII case ignored. */
int hs_eq_nocase(const char *a, size_t n, const char *b);

#endif
