/*
 * fuzz_common.c - the checks and the set-up the harnesses share (fuzz.h).
 */
#include "fuzz.h"

#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fuzz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("fuzz check failed: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    abort();
}

void fuzz_check_reply(const char *what, const hd_reply *r)
{
    int s = r->http_status;
    if (s != 200 && s != 400 && s != 413 && s != 422 && s != 500)
        fuzz_fail("%s: HTTP status %d", what, s);
    if (!r->body)
        fuzz_fail("%s: no body (status %d)", what, s);
    if (s != 200 && (r->body[0] != '{' || !strstr(r->body, "\"error\"")))
        fuzz_fail("%s: status %d without an error object: %.200s", what, s, r->body);
}

void fuzz_init_once(void)
{
    static int done;
    if (!done) {
        gsl_set_error_handler_off();
        done = 1;
    }
}
