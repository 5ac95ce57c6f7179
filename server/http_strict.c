/*
 * http_strict.c - the refusals of http_strict.h.  Everything here reads
 * only the strings it is given; nothing allocates.
 */
#include "http_strict.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* ASCII only: the locale must not change what a header name matches. */
int hs_lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c + ('a' - 'A') : c;
}

int hs_eq_nocase(const char *a, size_t n, const char *b)
{
    if (strlen(b) != n)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (hs_lower((unsigned char)a[i]) != hs_lower((unsigned char)b[i]))
            return 0;
    return 1;
}

/* RFC 9110 5.6.2 tchar. */
static int is_tchar(int c)
{
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
           (c != '\0' && strchr("!#$%&'*+-.^_`|~", c) != NULL);
}

static int is_ows(int c)
{
    return c == ' ' || c == '\t';
}

void hs_headers_add(hs_headers *h, const char *name, const char *value)
{
    size_t n = strlen(name);
    int token = n > 0;
    for (size_t i = 0; i < n && token; i++)
        token = is_tchar((unsigned char)name[i]);
    if (!token && !h->bad_name)
        h->bad_name = name;
    /* A name with whitespace is not one of these even if it spells one:
       it is refused above, not counted. */
    if (hs_eq_nocase(name, n, "content-length"))
        h->n_content_length++;
    else if (hs_eq_nocase(name, n, "transfer-encoding")) {
        if (h->n_transfer_encoding++ == 0)
            h->transfer_encoding = value;
    } else if (hs_eq_nocase(name, n, "host"))
        h->n_host++;
    else if (hs_eq_nocase(name, n, "content-type")) {
        if (h->n_content_type++ == 0)
            h->content_type = value;
    }
}

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static int
refuse(hs_refusal *out, int status, const char *code, const char *field, const char *fmt, ...)
{
    va_list ap;
    out->status = status;
    out->close = status != 415;
    out->code = code;
    snprintf(out->field, sizeof out->field, "%s", field);
    va_start(ap, fmt);
    vsnprintf(out->message, sizeof out->message, fmt, ap);
    va_end(ap);
    return 1;
}

/* n bytes of a client's text for an error message: printable ASCII only
 * (others become '?'), so the JSON stays valid UTF-8; cut to fit size. */
static const char *ascii(const char *s, size_t n, char *buf, size_t size)
{
    size_t i = 0;
    for (; i < n && i + 1 < size; i++)
        buf[i] = s[i] >= 0x20 && s[i] < 0x7f ? s[i] : '?';
    buf[i] = '\0';
    return buf;
}

/* The name with its surrounding whitespace dropped, for the error's field. */
static void trimmed_name(const char *name, char *buf, size_t size)
{
    while (is_ows((unsigned char)*name))
        name++;
    size_t n = strlen(name);
    while (n > 0 && is_ows((unsigned char)name[n - 1]))
        n--;
    ascii(name, n, buf, size);
}

/* Transfer-Encoding's list (RFC 9112 6.1): an unknown coding is a 501;
 * otherwise the value must be "chunked" alone. */
static int check_codings(const char *te, hs_refusal *out)
{
    const char *p = te;
    while (*p) {
        while (is_ows((unsigned char)*p) || *p == ',')
            p++;
        if (!*p)
            break;
        const char *s = p;
        while (*p && *p != ',')
            p++;
        size_t n = (size_t)(p - s);
        while (n > 0 && is_ows((unsigned char)s[n - 1]))
            n--;
        if (!hs_eq_nocase(s, n, "chunked")) {
            char name[41];
            return refuse(out, 501, "not_implemented", "Transfer-Encoding",
                          "transfer coding \"%s\" is not supported: send Content-Length or "
                          "Transfer-Encoding: chunked",
                          ascii(s, n, name, sizeof name));
        }
    }
    /* The library frames the body as chunked only for this exact value
       (any case); any other spelling of it would leave the body unread. */
    if (!hs_eq_nocase(te, strlen(te), "chunked"))
        return refuse(out, 400, "bad_request", "Transfer-Encoding",
                      "Transfer-Encoding must be exactly \"chunked\"");
    return 0;
}

int hs_check_headers(const hs_headers *h, int http10, hs_refusal *out)
{
    if (h->bad_name) {
        char name[48];
        trimmed_name(h->bad_name, name, sizeof name);
        return refuse(out, 400, "bad_request", name[0] ? name : "header",
                      "header name \"%s\" is not a token (no whitespace before the colon)", name);
    }
    if (h->n_content_length > 1)
        return refuse(out, 400, "bad_request", "Content-Length",
                      "more than one Content-Length header: the body's length is ambiguous");
    if (h->n_transfer_encoding > 1)
        return refuse(out, 400, "bad_request", "Transfer-Encoding",
                      "more than one Transfer-Encoding header: send one");
    if (h->n_content_length && h->n_transfer_encoding)
        return refuse(out, 400, "bad_request", "Content-Length",
                      "Content-Length together with Transfer-Encoding: the body's length is "
                      "ambiguous; send one of them");
    if (h->n_transfer_encoding && http10)
        return refuse(out, 400, "bad_request", "Transfer-Encoding",
                      "Transfer-Encoding in an HTTP/1.0 request (RFC 9112 6.1): send "
                      "Content-Length");
    if (h->n_transfer_encoding && check_codings(h->transfer_encoding, out))
        return 1;
    if (h->n_host > 1)
        return refuse(out, 400, "bad_request", "Host", "more than one Host header");
    if (h->n_host == 0 && !http10)
        return refuse(out, 400, "bad_request", "Host", "an HTTP/1.1 request needs a Host header");
    return 0;
}

int hs_check_target(const char *raw, size_t len, hs_refusal *out)
{
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)raw[i];
        if (c < 0x21 || c >= 0x7f)
            return refuse(out, 400, "bad_request", "path",
                          "byte 0x%02x in the request target: percent-encode it", c);
        /* %00 decodes to a NUL that would cut the path or a query value. */
        if (c == '%' && i + 2 < len && raw[i + 1] == '0' && raw[i + 2] == '0')
            return refuse(out, 400, "bad_request", "path",
                          "encoded NUL (%%00) in the request target");
    }
    return 0;
}

void hs_refuse_nul_target(hs_refusal *out)
{
    refuse(out, 400, "bad_request", "path", "NUL byte in the request target");
}

int hs_is_json_type(const char *ct)
{
    const char *p = ct;
    while (is_ows((unsigned char)*p))
        p++;
    const char *type = p;
    while (is_tchar((unsigned char)*p))
        p++;
    if (!hs_eq_nocase(type, (size_t)(p - type), "application") || *p++ != '/')
        return 0;
    const char *sub = p;
    while (is_tchar((unsigned char)*p))
        p++;
    size_t n = (size_t)(p - sub);
    if (!(hs_eq_nocase(sub, n, "json") || (n > 5 && hs_eq_nocase(sub + n - 5, 5, "+json"))))
        return 0;
    /* Parameters: *( OWS ";" OWS [ name "=" value ] ) */
    for (;;) {
        while (is_ows((unsigned char)*p))
            p++;
        if (!*p)
            return 1;
        if (*p++ != ';')
            return 0;
        while (is_ows((unsigned char)*p))
            p++;
        if (!*p || *p == ';')
            continue;
        const char *name = p;
        while (is_tchar((unsigned char)*p))
            p++;
        size_t nlen = (size_t)(p - name);
        if (nlen == 0 || *p++ != '=')
            return 0;
        const char *val = p;
        size_t vlen;
        if (*p == '"') { /* quoted-string; a backslash quotes the next byte */
            val = ++p;
            while (*p && *p != '"')
                p += p[0] == '\\' && p[1] ? 2 : 1;
            if (*p != '"')
                return 0;
            vlen = (size_t)(p - val);
            p++;
        } else {
            while (is_tchar((unsigned char)*p))
                p++;
            vlen = (size_t)(p - val);
            if (vlen == 0)
                return 0;
        }
        if (hs_eq_nocase(name, nlen, "charset") && !hs_eq_nocase(val, vlen, "utf-8"))
            return 0;
    }
}

int hs_check_media(const hs_headers *h, hs_refusal *out)
{
    static const char accepted[] = "application/json or application/*+json (a charset must be "
                                   "utf-8)";
    if (h->n_content_type == 0)
        return refuse(out, 415, "unsupported_media_type", "Content-Type",
                      "no Content-Type: the body must be sent as %s", accepted);
    if (h->n_content_type > 1)
        return refuse(out, 415, "unsupported_media_type", "Content-Type",
                      "more than one Content-Type header: send one, %s", accepted);
    if (!hs_is_json_type(h->content_type)) {
        char ct[61];
        return refuse(out, 415, "unsupported_media_type", "Content-Type",
                      "Content-Type \"%s\" is not accepted: send %s",
                      ascii(h->content_type, strlen(h->content_type), ct, sizeof ct), accepted);
    }
    return 0;
}
