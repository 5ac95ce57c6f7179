/*
 * strbuf.c - the growable text buffer (see strbuf.h).
 */
#include "strbuf.h"

#include "dtoa.h"
#include "jsonutil.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sb_reserve(strbuf *b, size_t extra)
{
    if (b->fail)
        return -1;
    if (b->cap - b->len > extra)
        return 0;
    size_t cap = b->cap ? b->cap : 256;
    while (cap - b->len <= extra) {
        if (cap > ((size_t)-1) / 2) {
            b->fail = 1;
            return -1;
        }
        cap *= 2;
    }
    char *s = realloc(b->s, cap);
    if (!s) {
        b->fail = 1;
        return -1;
    }
    b->s = s;
    b->cap = cap;
    return 0;
}

void sb_put(strbuf *b, const char *s, size_t n)
{
    if (sb_reserve(b, n) != 0)
        return;
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

void sb_puts(strbuf *b, const char *s)
{
    sb_put(b, s, strlen(s));
}

void sb_putc(strbuf *b, char c)
{
    if (sb_reserve(b, 1) != 0)
        return;
    b->s[b->len++] = c;
    b->s[b->len] = '\0';
}

void sb_printf(strbuf *b, const char *fmt, ...)
{
    va_list ap;
    if (sb_reserve(b, 64) != 0)
        return;
    /* Into the room there is; only a longer text needs a second pass. */
    va_start(ap, fmt);
    int n = vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->s[b->len] = '\0';
        b->fail = 1;
        return;
    }
    if ((size_t)n >= b->cap - b->len) {
        if (sb_reserve(b, (size_t)n) != 0)
            return;
        va_start(ap, fmt);
        vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
        va_end(ap);
    }
    b->len += (size_t)n;
}

void sb_number(strbuf *b, double x)
{
    if (sb_reserve(b, JU_NUMBER_BUF) != 0)
        return;
    b->len += (size_t)ju_format_number(x, b->s + b->len);
    b->s[b->len] = '\0';
}

void sb_long(strbuf *b, long x)
{
    if (sb_reserve(b, DTOA_BUF) != 0)
        return;
    b->len += (size_t)dtoa_long(x, b->s + b->len);
}

char *sb_finish(strbuf *b)
{
    char *s = b->s;
    if (b->fail) {
        free(s);
        s = NULL;
    } else if (!s && (s = malloc(1)) != NULL) {
        s[0] = '\0';
    }
    b->s = NULL;
    b->len = b->cap = 0;
    b->fail = 0;
    return s;
}

void sb_free(strbuf *b)
{
    free(b->s);
    b->s = NULL;
    b->len = b->cap = 0;
    b->fail = 0;
}
