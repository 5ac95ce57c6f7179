/*
 * jsonw.h - JSON written straight into a text buffer, no tree on the way.
 *
 * The writer keeps the comma state of each open object or array, so the
 * callers list members in order: jw_obj(w, "params") ... jw_end(w).  A key
 * is NULL for array elements and the top-level value.  The output is
 * compact (no whitespace), strings escaped as cJSON escapes them, numbers
 * in their shortest exact form (jsonutil.h; null if not finite), so an
 * answer is byte for byte what the cJSON printer gave.
 *
 * Errors: allocation failures are sticky in the buffer (strbuf.h); nesting
 * deeper than JW_MAX_DEPTH sets the same flag.  No global state.
 */
#ifndef COLIMPACT_JSONW_H
#define COLIMPACT_JSONW_H

#include "strbuf.h"

#include <stddef.h>

#define JW_MAX_DEPTH 16

typedef struct {
    strbuf *b;                       /* where the text goes (not owned) */
    int depth;                       /* open objects and arrays */
    unsigned char has[JW_MAX_DEPTH]; /* 1 once a member was written at that depth */
} jwriter;

/* A writer appending to b. */
void jw_init(jwriter *w, strbuf *b);

void jw_obj(jwriter *w, const char *key); /* open an object */
void jw_arr(jwriter *w, const char *key); /* open an array */
void jw_end_obj(jwriter *w);
void jw_end_arr(jwriter *w);

void jw_num(jwriter *w, const char *key, double x);
void jw_long(jwriter *w, const char *key, long x);
void jw_bool(jwriter *w, const char *key, int x);
void jw_null(jwriter *w, const char *key);
/* A string of at most max bytes of s (stops at a NUL before that). */
void jw_str(jwriter *w, const char *key, const char *s, size_t max);
/* null if s is NULL or empty, else jw_str. */
void jw_str_or_null(jwriter *w, const char *key, const char *s, size_t max);
/* [x[0]*scale, ..., x[n-1]*scale]. */
void jw_num_array(jwriter *w, const char *key, const double *x, int n, double scale);
/* [0, 1, ...] from flags (any non-zero byte is 1). */
void jw_flag_array(jwriter *w, const char *key, const unsigned char *flags, int n);
/* Text that is already JSON, as the value of key. */
void jw_raw(jwriter *w, const char *key, const char *json, size_t len);

#endif
