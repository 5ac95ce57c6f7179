/*
 * jsonutil.h - small JSON helpers around cJSON for the request handler.
 *
 * cJSON is lenient where colimpact's contract is strict (it reads "01",
 * "1.", raw control characters in strings, and numbers longer than 63
 * characters wrongly) and prints numbers with a tolerance (%1.15g is kept
 * when it reads back within DBL_EPSILON, not exactly).  These helpers close
 * both gaps: ju_check_syntax() validates the text against RFC 8259 before
 * cJSON sees it, and the ju_add_* functions write numbers that read back to
 * the very same double (null for non-finite values).
 *
 * Thread-safe: no global state.  Functions returning int give 0 on success
 * and -1 on failure (out of memory), unless said otherwise.
 */
#ifndef COLIMPACT_JSONUTIL_H
#define COLIMPACT_JSONUTIL_H

#include <stddef.h>
#include <cjson/cJSON.h>

#define JU_MAX_DEPTH  64 /* nesting of objects and arrays accepted */
#define JU_MAX_NUMBER 63 /* characters of one number (cJSON reads no more) */
#define JU_NUMBER_BUF 32 /* room for ju_format_number's output */

/* Strict RFC 8259 check: s[0..len) must hold exactly one JSON value with
   optional whitespace around it; strings must be valid UTF-8 without
   control characters or \u0000; nesting at most JU_MAX_DEPTH; numbers at
   most JU_MAX_NUMBER characters.  Returns 0, or -1 with *off set to the byte
   offset of the problem and *why to a static description (either may be
   NULL). */
int ju_check_syntax(const char *s, size_t len, size_t *off, const char **why);

/* The shortest of %.15g, %.16g, %.17g that reads back to exactly x, "0" for
   both zeros, "null" for a non-finite x, NUL-terminated: the text of
   dtoa_shortest() (server/dtoa.h, Ryu), byte-identical to that snprintf
   loop.  buf holds at least JU_NUMBER_BUF bytes.  Returns the length
   written. */
int ju_format_number(double x, char *buf);

/* Add name: x to obj, x written by ju_format_number (JSON null if x is not
   finite). */
int ju_add_number(cJSON *obj, const char *name, double x);
/* x in decimal, the text of %ld (dtoa_long()). */
int ju_add_long(cJSON *obj, const char *name, long x);
int ju_add_bool(cJSON *obj, const char *name, int x);
/* A string of at most max bytes (stops at a NUL before that). */
int ju_add_string(cJSON *obj, const char *name, const char *s, size_t max);
/* name: null, or a string of at most max bytes if s is non-empty. */
int ju_add_string_or_null(cJSON *obj, const char *name, const char *s, size_t max);
/* New empty object or array added to obj under name; NULL if out of memory. */
cJSON *ju_add_object(cJSON *obj, const char *name);
cJSON *ju_add_array(cJSON *obj, const char *name);

/* name: [x[0]*scale, ..., x[n-1]*scale], written in one text block (no
   cJSON node per element, so a 100000-sample history stays cheap). */
int ju_add_number_array(cJSON *obj, const char *name, const double *x, int n, double scale);
/* name: [0, 1, ...] from flags (any non-zero byte is 1). */
int ju_add_flag_array(cJSON *obj, const char *name, const unsigned char *flags, int n);

#endif
