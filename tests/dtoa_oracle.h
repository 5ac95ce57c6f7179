/* dtoa_oracle.h - ju_format_number as it was before server/dtoa.c: the
 * shortest of %.15g, %.16g, %.17g that reads back to x, "0" for both
 * zeros, "null" if not finite.  The oracle of tests/test_dtoa.c and the
 * baseline of bench/bench_dtoa.c (kept apart from dtoa.c's own snprintf
 * path so that the tests do not check that code against itself).
 * buf holds at least DTOA_BUF bytes; returns the length written. */
#ifndef COLIMPACT_DTOA_ORACLE_H
#define COLIMPACT_DTOA_ORACLE_H

#include "dtoa.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline int old_format(double x, char *buf)
{
    int len = 0;
    if (!isfinite(x)) {
        memcpy(buf, "null", 5);
        return 4;
    }
    if (x == 0) {
        memcpy(buf, "0", 2);
        return 1;
    }
    for (int prec = 15; prec <= 17; prec++) {
        len = snprintf(buf, DTOA_BUF, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return len;
}

#endif
