/* panels.c - the shared layout of the history figures (panels.h). */
#include "panels.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define MARGIN     16.0 /* around everything */
#define AREA_LEFT  70.0 /* cell left to area: tick labels and the y title */
#define AREA_RIGHT 22.0 /* area to cell right: the last x tick label */
#define NAME_H     20.0 /* the area's name above it */
#define AXIS_H     42.0 /* x tick labels and title below it */
#define ROW_GAP    10.0

/* The y range of the curves' points inside [x_lo, x_hi], zero included,
   padded by 6%. */
static void y_range(const panel_def *d, double *lo, double *hi)
{
    *lo = 0.0;
    *hi = 0.0;
    for (int k = 0; k < d->n_c; k++)
        for (int i = 0; i < d->c[k].n; i++) {
            double x = d->c[k].x[i], y = d->c[k].y[i];
            if (!isfinite(x) || !isfinite(y) || x < d->x_lo || x > d->x_hi)
                continue;
            *lo = fmin(*lo, y);
            *hi = fmax(*hi, y);
        }
    plot_pad_range(lo, hi, 0.06, PLOT_LINEAR);
}

/* One area in its own group: the name, the shaded intervals, the curves
   (clipped), the frame and the axes. */
static void draw_area(strbuf *b, const panel_def *d, double x, double y, double w, double h, int id)
{
    plot_area a = {x, y, w, h, d->x_lo, d->x_hi, 0.0, 1.0, PLOT_LINEAR, PLOT_LINEAR, id};
    y_range(d, &a.y_lo, &a.y_hi);
    plot_group_begin(b, "plot");
    if (d->name)
        plot_text(b, x, y - 7.0, 12, "start", NULL, d->name);
    plot_clip_begin(b, &a);
    for (int i = 0; i < d->n_band; i++)
        plot_band_x(b, &a, d->band[i].start, d->band[i].end,
                    d->band_fill ? d->band_fill : PANEL_CONTACT_FILL);
    plot_zero_lines(b, &a);
    for (int i = 0; i < d->n_vx; i++)
        plot_vline(b, &a, d->vx[i], (plot_style){"#888", 0.8, "2 3"});
    for (int k = 0; k < d->n_c; k++)
        plot_line(b, &a, d->c[k].x, d->c[k].y, d->c[k].n, d->c[k].s);
    plot_clip_end(b);
    plot_frame(b, &a);
    plot_x_axis(b, &a, d->x_title);
    plot_y_axis(b, &a, d->y_title);
    plot_group_end(b);
}

void panels_draw(strbuf *svg, const panel_layout *lay)
{
    const double W = lay->width, inner = W - 2.0 * MARGIN;
    const int cols = lay->cols > 0 ? lay->cols : 1, rows = (lay->n_p + cols - 1) / cols;
    const double cw = inner / cols, ch = NAME_H + lay->area_h + AXIS_H + ROW_GAP;
    strbuf body = STRBUF_INIT;
    const double top = MARGIN + plot_title(&body, MARGIN, MARGIN, inner, 16, lay->title) + 14.0;
    for (int i = 0; i < lay->n_p; i++) {
        double cx = MARGIN + (i % cols) * cw, cy = top + (i / cols) * ch;
        draw_area(&body, &lay->p[i], cx + AREA_LEFT, cy + NAME_H, cw - AREA_LEFT - AREA_RIGHT,
                  lay->area_h, i + 1);
    }
    double y = top + rows * ch;
    y += plot_legend(&body, MARGIN + 8.0, y, inner - 16.0, 12, lay->keys, lay->n_keys);
    y += 10.0;
    y += plot_caption(&body, MARGIN + 8.0, y, inner - 16.0, 11, lay->caption, lay->n_caption);
    char *doc = plot_document(&body, W, ceil(y + 16.0), lay->title);
    if (doc)
        sb_puts(svg, doc);
    else
        svg->fail = 1;
    free(doc);
}

double panels_at(const double *x, const double *y, int n, double t)
{
    if (n <= 0)
        return NAN;
    if (t <= x[0])
        return y[0];
    if (t >= x[n - 1])
        return y[n - 1];
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (x[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    double w = (t - x[lo]) / (x[hi] - x[lo]);
    return y[lo] + w * (y[hi] - y[lo]);
}

static const double *series_of(const ci_result *r, panel_kind k)
{
    switch (k) {
    case PANEL_U0:
        return r->h_u0;
    case PANEL_DU0:
        return r->h_du0;
    case PANEL_F:
        return r->h_f;
    case PANEL_P:
        break;
    }
    return r->h_P;
}

#define PANEL_MAX_SERIES 4
#define PANEL_MAX_AREAS  4

int panels_history(strbuf *svg, const panel_history *h)
{
    static const char *const names[] = {"(%c) mass displacement", "(%c) mass velocity",
                                        "(%c) flexural amplitude", "(%c) average axial load"};
    static const char *const y_titles[] = {"u0", "u0'", "f", "P (compression < 0)"};
    const int ns = h->n_s < PANEL_MAX_SERIES ? h->n_s : PANEL_MAX_SERIES;
    const int na = h->n_kinds < PANEL_MAX_AREAS ? h->n_kinds : PANEL_MAX_AREAS;
    for (int k = 0; k < ns; k++)
        if (!h->s[k].r || h->s[k].r->n_hist < 2)
            return -1;
    panel_curve c[PANEL_MAX_AREAS][PANEL_MAX_SERIES];
    panel_def d[PANEL_MAX_AREAS];
    char name[PANEL_MAX_AREAS][48];
    const ci_result *sh = h->shade >= 0 && h->shade < ns ? h->s[h->shade].r : NULL;
    for (int i = 0; i < na; i++) {
        panel_kind kind = h->kinds[i];
        snprintf(name[i], sizeof name[i], names[kind], 'a' + i);
        for (int k = 0; k < ns; k++)
            c[i][k] = (panel_curve){h->s[k].r->h_tau, series_of(h->s[k].r, kind), h->s[k].r->n_hist,
                                    h->s[k].style};
        d[i] = (panel_def){name[i], "tau", y_titles[kind],     0.0,   h->tau_hi, c[i], ns,
                           NULL,    0,     PANEL_CONTACT_FILL, h->vx, h->n_vx};
        if (sh) {
            d[i].band = sh->contacts;
            d[i].n_band = sh->n_contacts < CI_MAX_CONTACTS ? sh->n_contacts : CI_MAX_CONTACTS;
        }
    }
    plot_key keys[PANEL_MAX_SERIES + 1];
    int nk = 0;
    for (int k = 0; k < ns; k++)
        keys[nk++] = (plot_key){h->s[k].label, h->s[k].style, PLOT_MARK_NONE, NULL};
    if (sh && h->shade_label)
        keys[nk++] =
            (plot_key){h->shade_label, {NULL, 0.0, NULL}, PLOT_MARK_NONE, PANEL_CONTACT_FILL};
    const int cols = na == 4 ? 2 : 1;
    panel_layout lay = {cols == 2 ? 980.0 : 720.0,
                        cols == 2 ? 190.0 : 150.0,
                        h->title,
                        d,
                        na,
                        cols,
                        keys,
                        nk,
                        h->caption,
                        h->n_caption};
    panels_draw(svg, &lay);
    return 0;
}
