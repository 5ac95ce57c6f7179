/* err.c - filling a ci_error: the status, the field it names and the
 * reason, for every model and check of the core; and the numbers as the
 * reasons quote them. */
#include "core_int.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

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

const char *ci_num_text(double x, char buf[CI_NUM_TEXT_LEN])
{
    int p = 1;
    for (; p < 17; p++) {
        snprintf(buf, CI_NUM_TEXT_LEN, "%.*g", p, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    if (isfinite(x) && fabs(x) >= DBL_MIN && p < 6)
        p = 6; /* the same digits: %g writes no trailing zeros */
    snprintf(buf, CI_NUM_TEXT_LEN, "%.*g", p, x);
    return buf;
}
