/*
 * jsonutil.c - strict JSON syntax check and exact number output.
 * See jsonutil.h.
 */
#include "jsonutil.h"

#include "dtoa.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- strict syntax check ------------------------------------------------ */

typedef struct {
    const unsigned char *s;
    size_t n, i;
    int depth;
    const char *why;
} scan;

static int scan_fail(scan *p, const char *why)
{
    p->why = why;
    return -1;
}

static void skip_ws(scan *p)
{
    while (p->i < p->n) {
        unsigned char c = p->s[p->i];
        if (c != ' ' && c != '\t' && c != '\n' && c != '\r')
            break;
        p->i++;
    }
}

static int is_digit(scan *p)
{
    return p->i < p->n && p->s[p->i] >= '0' && p->s[p->i] <= '9';
}

/* Value of four hex digits, or -1. */
static long hex4(const unsigned char *h)
{
    long u = 0;
    for (int k = 0; k < 4; k++) {
        unsigned char c = h[k];
        int d = c >= '0' && c <= '9'   ? c - '0'
                : c >= 'a' && c <= 'f' ? c - 'a' + 10
                : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                       : -1;
        if (d < 0)
            return -1;
        u = u * 16 + d;
    }
    return u;
}

/* One UTF-8 sequence of two to four bytes starting at p->i (RFC 3629:
   no overlong forms, no surrogates, nothing above U+10FFFF). */
static int scan_utf8(scan *p)
{
    unsigned char c = p->s[p->i];
    unsigned char lo = 0x80, hi = 0xBF;
    int extra;

    if (c >= 0xC2 && c <= 0xDF) {
        extra = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
        extra = 2;
        if (c == 0xE0)
            lo = 0xA0;
        if (c == 0xED)
            hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        extra = 3;
        if (c == 0xF0)
            lo = 0x90;
        if (c == 0xF4)
            hi = 0x8F;
    } else {
        return scan_fail(p, "invalid UTF-8 in string");
    }
    for (int k = 1; k <= extra; k++) {
        if (p->i + (size_t)k >= p->n)
            return scan_fail(p, "truncated UTF-8 sequence");
        unsigned char d = p->s[p->i + (size_t)k];
        unsigned char dlo = k == 1 ? lo : 0x80, dhi = k == 1 ? hi : 0xBF;
        if (d < dlo || d > dhi)
            return scan_fail(p, "invalid UTF-8 in string");
    }
    p->i += (size_t)extra + 1;
    return 0;
}

static int scan_string(scan *p)
{
    p->i++; /* opening quote */
    for (;;) {
        if (p->i >= p->n)
            return scan_fail(p, "unterminated string");
        unsigned char c = p->s[p->i];
        if (c == '"') {
            p->i++;
            return 0;
        }
        if (c < 0x20)
            return scan_fail(p, "control character in string");
        if (c == '\\') {
            p->i++;
            if (p->i >= p->n)
                return scan_fail(p, "unterminated string");
            c = p->s[p->i];
            if (c == 'u') {
                if (p->n - p->i < 5)
                    return scan_fail(p, "truncated \\u escape");
                long u = hex4(p->s + p->i + 1);
                if (u < 0)
                    return scan_fail(p, "invalid \\u escape");
                if (u == 0)
                    return scan_fail(p, "\\u0000 is not accepted in strings");
                if (u >= 0xDC00 && u <= 0xDFFF)
                    return scan_fail(p, "unpaired UTF-16 surrogate in \\u escape");
                p->i += 5;
                if (u >= 0xD800 && u <= 0xDBFF) {
                    long lo = -1;
                    if (p->n - p->i >= 6 && p->s[p->i] == '\\' && p->s[p->i + 1] == 'u')
                        lo = hex4(p->s + p->i + 2);
                    if (lo < 0xDC00 || lo > 0xDFFF)
                        return scan_fail(p, "unpaired UTF-16 surrogate in \\u escape");
                    p->i += 6;
                }
            } else if (c && strchr("\"\\/bfnrt", c)) {
                p->i++;
            } else {
                return scan_fail(p, "invalid escape in string");
            }
        } else if (c < 0x80) {
            p->i++;
        } else if (scan_utf8(p) != 0) {
            return -1;
        }
    }
}

static int scan_number(scan *p)
{
    size_t start = p->i;
    if (p->s[p->i] == '-')
        p->i++;
    if (p->i < p->n && p->s[p->i] == '0') {
        p->i++;
    } else if (p->i < p->n && p->s[p->i] >= '1' && p->s[p->i] <= '9') {
        while (is_digit(p))
            p->i++;
    } else {
        return scan_fail(p, "invalid number");
    }
    if (p->i < p->n && p->s[p->i] == '.') {
        p->i++;
        if (!is_digit(p))
            return scan_fail(p, "invalid number: digit expected after '.'");
        while (is_digit(p))
            p->i++;
    }
    if (p->i < p->n && (p->s[p->i] == 'e' || p->s[p->i] == 'E')) {
        p->i++;
        if (p->i < p->n && (p->s[p->i] == '+' || p->s[p->i] == '-'))
            p->i++;
        if (!is_digit(p))
            return scan_fail(p, "invalid number: digit expected in exponent");
        while (is_digit(p))
            p->i++;
    }
    if (p->i - start > JU_MAX_NUMBER) {
        p->i = start;
        return scan_fail(p, "number longer than 63 characters");
    }
    return 0;
}

static int scan_literal(scan *p, const char *word)
{
    size_t k = strlen(word);
    if (p->n - p->i < k || memcmp(p->s + p->i, word, k) != 0)
        return scan_fail(p, "invalid literal");
    p->i += k;
    return 0;
}

static int scan_value(scan *p);

/* Object or array: open is '{' or '['. */
static int scan_container(scan *p, unsigned char open)
{
    unsigned char close = open == '{' ? '}' : ']';
    if (++p->depth > JU_MAX_DEPTH)
        return scan_fail(p, "nesting too deep");
    p->i++;
    skip_ws(p);
    if (p->i < p->n && p->s[p->i] == close) {
        p->i++;
        p->depth--;
        return 0;
    }
    for (;;) {
        if (open == '{') {
            if (p->i >= p->n || p->s[p->i] != '"')
                return scan_fail(p, "string key expected");
            if (scan_string(p) != 0)
                return -1;
            skip_ws(p);
            if (p->i >= p->n || p->s[p->i] != ':')
                return scan_fail(p, "':' expected");
            p->i++;
            skip_ws(p);
        }
        if (scan_value(p) != 0)
            return -1;
        skip_ws(p);
        if (p->i >= p->n)
            return scan_fail(p, open == '{' ? "unterminated object" : "unterminated array");
        if (p->s[p->i] == close) {
            p->i++;
            p->depth--;
            return 0;
        }
        if (p->s[p->i] != ',')
            return scan_fail(p, open == '{' ? "',' or '}' expected" : "',' or ']' expected");
        p->i++;
        skip_ws(p);
    }
}

static int scan_value(scan *p)
{
    if (p->i >= p->n)
        return scan_fail(p, "value expected");
    switch (p->s[p->i]) {
    case '{':
    case '[':
        return scan_container(p, p->s[p->i]);
    case '"':
        return scan_string(p);
    case 't':
        return scan_literal(p, "true");
    case 'f':
        return scan_literal(p, "false");
    case 'n':
        return scan_literal(p, "null");
    default:
        if (p->s[p->i] == '-' || (p->s[p->i] >= '0' && p->s[p->i] <= '9'))
            return scan_number(p);
        return scan_fail(p, "unexpected character");
    }
}

int ju_check_syntax(const char *s, size_t len, size_t *off, const char **why)
{
    scan p = {(const unsigned char *)s, s ? len : 0, 0, 0, NULL};
    int rc;

    skip_ws(&p);
    if (p.i >= p.n) {
        rc = scan_fail(&p, "empty body");
    } else if ((rc = scan_value(&p)) == 0) {
        skip_ws(&p);
        if (p.i < p.n)
            rc = scan_fail(&p, "unexpected text after the JSON value");
    }
    if (rc != 0) {
        if (off)
            *off = p.i;
        if (why)
            *why = p.why;
    }
    return rc;
}

size_t ju_skip_ws(const char *s, size_t len, size_t i)
{
    scan p = {(const unsigned char *)s, len, i < len ? i : len, 0, NULL};
    skip_ws(&p);
    return p.i;
}

size_t ju_value_end(const char *s, size_t len, size_t i)
{
    scan p = {(const unsigned char *)s, len, i < len ? i : len, 0, NULL};
    return scan_value(&p) == 0 ? p.i : len;
}

/* ---- exact numbers (server/dtoa.c) ---------------------------------------- */

_Static_assert(JU_NUMBER_BUF >= DTOA_BUF, "ju_format_number's buffer holds dtoa_shortest's text");

int ju_format_number(double x, char *buf)
{
    return dtoa_shortest(x, buf);
}
