/*
 * jsonw.c - the JSON writer (see jsonw.h).
 */
#include "jsonw.h"

#include "jsonutil.h"

#include <string.h>

void jw_init(jwriter *w, strbuf *b)
{
    w->b = b;
    w->depth = 0;
    w->has[0] = 0;
}

/* The comma and "key": before a value, with room for extra more bytes
   after them; 0, or -1 when the buffer failed (nothing to write then). */
static int member_room(jwriter *w, const char *key, size_t extra)
{
    strbuf *b = w->b;
    size_t klen = key ? strlen(key) : 0;
    if (sb_reserve(b, klen + 4 + extra) != 0)
        return -1;
    char *p = b->s + b->len;
    if (w->has[w->depth])
        *p++ = ',';
    w->has[w->depth] = 1;
    if (key) { /* keys are the service's own names: nothing to escape */
        *p++ = '"';
        memcpy(p, key, klen);
        p += klen;
        *p++ = '"';
        *p++ = ':';
    }
    b->len = (size_t)(p - b->s);
    b->s[b->len] = '\0';
    return 0;
}

static void member(jwriter *w, const char *key)
{
    member_room(w, key, 0);
}

static void open_with(jwriter *w, const char *key, char c)
{
    member(w, key);
    sb_putc(w->b, c);
    if (w->depth + 1 >= JW_MAX_DEPTH) {
        w->b->fail = 1;
        return;
    }
    w->has[++w->depth] = 0;
}

static void close_with(jwriter *w, char c)
{
    sb_putc(w->b, c);
    if (w->depth > 0)
        w->depth--;
}

void jw_obj(jwriter *w, const char *key)
{
    open_with(w, key, '{');
}

void jw_arr(jwriter *w, const char *key)
{
    open_with(w, key, '[');
}

void jw_end_obj(jwriter *w)
{
    close_with(w, '}');
}

void jw_end_arr(jwriter *w)
{
    close_with(w, ']');
}

void jw_num(jwriter *w, const char *key, double x)
{
    strbuf *b = w->b;
    if (member_room(w, key, JU_NUMBER_BUF) != 0)
        return;
    b->len += (size_t)ju_format_number(x, b->s + b->len);
}

void jw_long(jwriter *w, const char *key, long x)
{
    member(w, key);
    sb_long(w->b, x);
}

void jw_bool(jwriter *w, const char *key, int x)
{
    member(w, key);
    if (x)
        sb_put(w->b, "true", 4);
    else
        sb_put(w->b, "false", 5);
}

void jw_null(jwriter *w, const char *key)
{
    member(w, key);
    sb_put(w->b, "null", 4);
}

void jw_str(jwriter *w, const char *key, const char *s, size_t max)
{
    static const char hex[] = "0123456789abcdef";
    strbuf *b = w->b;
    size_t n = strnlen(s, max), run = 0;
    if (member_room(w, key, n + 2) != 0)
        return;
    b->s[b->len++] = '"';
    b->s[b->len] = '\0';
    /* Runs of plain bytes in one copy; cJSON's escapes for the rest. */
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c >= 0x20 && c != '"' && c != '\\') {
            run++;
            continue;
        }
        sb_put(b, s + i - run, run);
        run = 0;
        char esc[6] = {'\\', 0, 0, 0, 0, 0};
        size_t len = 2;
        switch (c) {
        case '"':
            esc[1] = '"';
            break;
        case '\\':
            esc[1] = '\\';
            break;
        case '\b':
            esc[1] = 'b';
            break;
        case '\f':
            esc[1] = 'f';
            break;
        case '\n':
            esc[1] = 'n';
            break;
        case '\r':
            esc[1] = 'r';
            break;
        case '\t':
            esc[1] = 't';
            break;
        default:
            esc[1] = 'u';
            esc[2] = '0';
            esc[3] = '0';
            esc[4] = hex[c >> 4];
            esc[5] = hex[c & 15];
            len = 6;
        }
        sb_put(b, esc, len);
    }
    sb_put(b, s + n - run, run);
    sb_putc(b, '"');
}

void jw_str_or_null(jwriter *w, const char *key, const char *s, size_t max)
{
    if (!s || !s[0] || max == 0)
        jw_null(w, key);
    else
        jw_str(w, key, s, max);
}

void jw_num_array(jwriter *w, const char *key, const double *x, int n, double scale)
{
    strbuf *b = w->b;
    member(w, key);
    /* One reservation for the whole array: the loop appends without checks. */
    if (sb_reserve(b, 2 + (size_t)(n > 0 ? n : 0) * (JU_NUMBER_BUF + 1)) != 0)
        return;
    b->s[b->len++] = '[';
    for (int i = 0; i < n; i++) {
        if (i > 0)
            b->s[b->len++] = ',';
        b->len += (size_t)ju_format_number(x[i] * scale, b->s + b->len);
    }
    b->s[b->len++] = ']';
    b->s[b->len] = '\0';
}

void jw_flag_array(jwriter *w, const char *key, const unsigned char *flags, int n)
{
    strbuf *b = w->b;
    member(w, key);
    if (sb_reserve(b, 2 + (size_t)(n > 0 ? n : 0) * 2) != 0)
        return;
    b->s[b->len++] = '[';
    for (int i = 0; i < n; i++) {
        if (i > 0)
            b->s[b->len++] = ',';
        b->s[b->len++] = flags[i] ? '1' : '0';
    }
    b->s[b->len++] = ']';
    b->s[b->len] = '\0';
}

void jw_raw(jwriter *w, const char *key, const char *json, size_t len)
{
    member(w, key);
    sb_put(w->b, json, len);
}
