/* err.c - filling a ci_error: the status, the field it names and the
 * reason, for every model and check of the core. */
#include "core_int.h"

#include <stdarg.h>
#include <stdio.h>

ci_status err_fail(ci_error *err, ci_status st, const char *field, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        err->status = st;
        snprintf(err->field, sizeof err->field, "%s", field ? field : "");
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return st;
}

ci_status err_cancelled(ci_error *err, const char *what, long steps)
{
    return err_fail(err, CI_ECANCELLED, "options.max_seconds",
                    "%s cancelled after %ld steps: the deadline passed or the client went away",
                    what, steps);
}
