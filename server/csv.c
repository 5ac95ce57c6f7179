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

/* One column of the table: its header, its samples (NULL for the contact
   flags) and the factor they are written with (1 for nondimensional). */
typedef struct {
    const char *name;
    const double *data;
    double scale;
} csv_column;

/* The table's columns in their order: the chosen series, then, with sc, the
   same series in SI units (contact has no SI column).  Returns the count. */
static int csv_columns(csv_column *col, const ci_result *r, const ci_scales *sc, unsigned series)
{
    int n = 0;
    for (int pass = 0; pass < (sc ? 2 : 1); pass++)
        for (int s = 0; s < HD_S_COUNT; s++) {
            hd_series k = (hd_series)s;
            if (!((series >> s) & 1u) || (pass && k == HD_S_contact))
                continue;
            col[n].name = pass ? hd_series_si_name(k) : hd_series_name(k);
            col[n].data = k == HD_S_contact ? NULL : hd_series_data(r, k);
            col[n].scale = pass ? hd_series_scale(sc, k) : 1;
            n++;
        }
    return n;
}

/* Sample i of a column: the contact flag as 0 or 1, else the scaled value. */
static void put_cell(strbuf *b, const csv_column *c, const ci_result *r, int i)
{
    if (!c->data)
        sb_putc(b, r->h_contact[i] ? '1' : '0');
    else
        put_value(b, c->data[i] * c->scale);
}

char *hd_solve_csv(const hd_solve_req *req, const ci_result *r)
{
    const ci_scales *sc = req->physical ? &req->scales : NULL;
    unsigned series = req->output.series;
    int n = hd_has_history(r) ? r->n_hist : 0, cols = 0;
    strbuf b = STRBUF_INIT;
    csv_column col[2 * HD_S_COUNT];
    int ncol = csv_columns(col, r, sc, series);

    for (int s = 0; s < HD_S_COUNT; s++)
        cols += (series >> s) & 1u;
    sb_reserve(&b, 128 + (size_t)n * (size_t)cols * (sc ? 2 : 1) * 24);
    for (int c = 0; c < ncol; c++) {
        if (c)
            sb_putc(&b, ',');
        sb_puts(&b, col[c].name);
    }
    sb_putc(&b, '\n');
    for (int i = 0; i < n; i++) {
        for (int c = 0; c < ncol; c++) {
            if (c)
                sb_putc(&b, ',');
            put_cell(&b, &col[c], r, i);
        }
        sb_putc(&b, '\n');
    }
    return sb_finish(&b);
}
