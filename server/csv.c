/*
 * csv.c - a solve answer's history as a CSV table (RFC 4180 fields, LF line
 * ends, a header line): one row per sample, the chosen series in their
 * order (output.h), then, for a physical request, the same series in SI
 * units under their SI names.  Numbers are written exactly, as in JSON.
 */
#include "response.h"
#include "strbuf.h"

#include <math.h>

/* A number, or an empty field when it is not finite. */
static void put_value(strbuf *b, double x)
{
    if (isfinite(x))
        sb_number(b, x);
}

char *hd_solve_csv(const hd_solve_req *req, const ci_result *r)
{
    const ci_scales *sc = req->physical ? &req->scales : NULL;
    unsigned series = req->output.series;
    int n = hd_has_history(r) ? r->n_hist : 0, cols = 0;
    strbuf b = STRBUF_INIT;

    for (int s = 0; s < HD_S_COUNT; s++)
        cols += (series >> s) & 1u;
    sb_reserve(&b, 128 + (size_t)n * (size_t)cols * (sc ? 2 : 1) * 24);
    for (int pass = 0; pass < (sc ? 2 : 1); pass++) {
        for (int s = 0; s < HD_S_COUNT; s++) {
            if (!((series >> s) & 1u) || (pass && s == HD_S_contact))
                continue;
            if (b.len)
                sb_putc(&b, ',');
            sb_puts(&b, pass ? hd_series_si_name((hd_series)s) : hd_series_name((hd_series)s));
        }
    }
    sb_putc(&b, '\n');
    for (int i = 0; i < n; i++) {
        int first = 1;
        for (int pass = 0; pass < (sc ? 2 : 1); pass++) {
            for (int s = 0; s < HD_S_COUNT; s++) {
                if (!((series >> s) & 1u) || (pass && s == HD_S_contact))
                    continue;
                if (!first)
                    sb_putc(&b, ',');
                first = 0;
                if (s == HD_S_contact)
                    sb_putc(&b, r->h_contact[i] ? '1' : '0');
                else
                    put_value(&b, hd_series_data(r, (hd_series)s)[i] *
                                      (pass ? hd_series_scale(sc, (hd_series)s) : 1));
            }
        }
        sb_putc(&b, '\n');
    }
    return sb_finish(&b);
}
