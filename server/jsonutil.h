/*
 * jsonutil.h - the strict syntax check in front of cJSON, and exact numbers.
 *
 * cJSON is lenient where colimpact's contract is strict (it reads "01",
 * "1.", raw control characters in strings, and numbers longer than 63
 * characters wrongly) and prints numbers with a tolerance (%1.15g is kept
 * when it reads back within DBL_EPSILON, not exactly).  ju_check_syntax()
 * validates the text against RFC 8259 before cJSON sees it, and
 * ju_format_number() writes numbers that read back to the very same double
 * (the answers are written with it, by jsonw.h, without cJSON).
 *
 * Thread-safe: no global state.  Functions returning int give 0 on success
 * and -1 on failure (out of memory), unless said otherwise.
 */
#ifndef COLIMPACT_JSONUTIL_H
#define COLIMPACT_JSONUTIL_H

#include <stddef.h>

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

/* Offsets in a document ju_check_syntax accepted: past the whitespace at
   s[i..], and past the value (of any kind) that starts at s[i]; len when
   the text ends first. */
size_t ju_skip_ws(const char *s, size_t len, size_t i);
size_t ju_value_end(const char *s, size_t len, size_t i);

/* The shortest of %.15g, %.16g, %.17g that reads back to exactly x, "0" for
   both zeros, "null" for a non-finite x, NUL-terminated: the text of
   dtoa_shortest() (server/dtoa.h, Schubfach), byte-identical to that snprintf
   loop.  buf holds at least JU_NUMBER_BUF bytes.  Returns the length
   written. */
int ju_format_number(double x, char *buf);

#endif
