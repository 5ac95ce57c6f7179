/*
 * strbuf.h - a growable text buffer, the one every writer of the service
 * appends to (JSON answers, CSV, SVG pictures, batch streams).
 *
 * A failed allocation sets a sticky flag: later appends do nothing and
 * sb_finish() returns NULL, so a writer appends freely and checks once at
 * the end.  The text is always NUL-terminated while the buffer is healthy.
 * Not thread-safe: one buffer per writer.  No global state.
 */
#ifndef COLIMPACT_STRBUF_H
#define COLIMPACT_STRBUF_H

#include <stddef.h>

typedef struct {
    char *s;    /* the text (NULL until the first append); owned by the buffer */
    size_t len; /* bytes of text, not counting the NUL */
    size_t cap; /* bytes allocated */
    int fail;   /* an allocation failed: the text is incomplete */
} strbuf;

/* An empty buffer (no allocation yet). */
#define STRBUF_INIT                                                                                \
    {                                                                                              \
        NULL, 0, 0, 0                                                                              \
    }

/* Room for at least extra more bytes (and the NUL); 0 or -1 (and fail set).
   A writer that knows its size reserves once and appends without checks. */
int sb_reserve(strbuf *b, size_t extra);

/* Append n bytes of s (s may hold NULs). */
void sb_put(strbuf *b, const char *s, size_t n);
/* Append a NUL-terminated string. */
void sb_puts(strbuf *b, const char *s);
/* Append one character. */
void sb_putc(strbuf *b, char c);
/* Append printf-style text. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
void sb_printf(strbuf *b, const char *fmt, ...);

/* Append a double in its shortest exact form (jsonutil.h: ju_format_number;
   "null" if not finite). */
void sb_number(strbuf *b, double x);
/* Append a decimal integer. */
void sb_long(strbuf *b, long x);

/* The text, handed to the caller (free() it), or NULL when an append
   failed (then the buffer's memory is released).  The buffer is empty
   after. */
char *sb_finish(strbuf *b);
/* Release the buffer's memory; it is empty after. */
void sb_free(strbuf *b);

#endif
