/* curves.c - sweeps, crossings and the page layout of Figs. 8-12 and 14
   (curves.h). */
#include "curves.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PAGE_LEFT  72.0 /* room for the y axis's labels and title */
#define PAGE_RIGHT 24.0
#define TITLE_SIZE 15.0
#define TEXT_SIZE  11.0

void fc_logspace(double lo, double hi, int n, double *x)
{
    for (int i = 0; i < n; i++)
        x[i] = lo * pow(hi / lo, (double)i / (n - 1));
    x[n - 1] = hi;
}

int fc_sweep(const ci_params *base, ci_vary vary, const double *x, int n, ci_sweep_point *out)
{
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = 1;
    ci_sweep_req rq = {CI_MODEL_FIRST_ORDER, base, &o, vary, x, n, 2};
    ci_error err;
    if (ci_sweep(&rq, out, &err) != CI_OK)
        return -1;
    for (int i = 0; i < n; i++)
        if (out[i].status != CI_OK)
            return -1;
    return 0;
}

void fc_cr_of(const ci_sweep_point *out, int n, double *cr)
{
    for (int i = 0; i < n; i++)
        cr[i] = out[i].cr_raw;
}

static double cross(const double *x, const double *y, int n, double level, int from, int *at,
                    int down)
{
    for (int i = from > 0 ? from : 1; i < n; i++) {
        int a = y[i - 1] >= level, b = y[i] >= level;
        if (!(isfinite(y[i - 1]) && isfinite(y[i])) || a == b || a != down)
            continue;
        double t = (level - y[i - 1]) / (y[i] - y[i - 1]);
        if (at)
            *at = i;
        return exp(log(x[i - 1]) + t * (log(x[i]) - log(x[i - 1])));
    }
    if (at)
        *at = n;
    return NAN;
}

double fc_cross_down(const double *x, const double *y, int n, double level, int from, int *at)
{
    return cross(x, y, n, level, from, at, 1);
}

double fc_cross_up(const double *x, const double *y, int n, double level, int from, int *at)
{
    return cross(x, y, n, level, from, at, 0);
}

int fc_cr(ci_model model, const ci_params *p, int lift_off, double *cr, double *peak)
{
    ci_options o;
    ci_options_default(&o);
    o.history = 0;
    o.cr_only = !lift_off;
    o.fe_elements = FC_FE_ELEMENTS;
    ci_result r;
    memset(&r, 0, sizeof r);
    if (ci_solve(model, p, &o, &r, NULL) != CI_OK)
        return -1;
    *cr = lift_off ? r.cr_liftoff : r.cr_raw;
    if (peak)
        *peak = r.peak_load_primary;
    ci_result_free(&r);
    return 0;
}

void fc_page_start(fc_page *pg, double W, const char *title)
{
    memset(pg, 0, sizeof *pg);
    pg->W = W;
    pg->y = 12 + plot_title(&pg->body, 12, 12, W - 24, TITLE_SIZE, title) + 20;
}

void fc_page_place(fc_page *pg, double h, plot_area *a)
{
    a->x = PAGE_LEFT;
    a->y = pg->y;
    a->w = pg->W - PAGE_LEFT - PAGE_RIGHT;
    a->h = h;
    a->id = pg->n_areas + 1;
}

void fc_area_open(fc_page *pg, const plot_area *a)
{
    pg->n_areas++;
    plot_group_begin(&pg->body, "plot");
    plot_clip_begin(&pg->body, a);
}

void fc_area_close(fc_page *pg, const plot_area *a, const char *x_title, const char *y_title)
{
    plot_clip_end(&pg->body);
    plot_frame(&pg->body, a);
    plot_x_axis(&pg->body, a, x_title);
    plot_y_axis(&pg->body, a, y_title);
    plot_group_end(&pg->body);
    pg->y = a->y + a->h + 46;
}

void fc_page_legend(fc_page *pg, const plot_key *k, int n)
{
    pg->y += plot_legend(&pg->body, PAGE_LEFT - 40, pg->y, pg->W - PAGE_LEFT + 40 - PAGE_RIGHT,
                         TEXT_SIZE, k, n) +
             8;
}

void fc_page_caption(fc_page *pg, const char *const *lines, int n)
{
    pg->y += plot_caption(&pg->body, PAGE_LEFT - 40, pg->y, pg->W - PAGE_LEFT + 40 - PAGE_RIGHT,
                          TEXT_SIZE - 1, lines, n) +
             8;
}

int fc_page_finish(fc_page *pg, strbuf *svg, const char *title)
{
    char *doc = plot_document(&pg->body, pg->W, ceil(pg->y + 6), title);
    if (!doc)
        return -1;
    sb_puts(svg, doc);
    free(doc);
    return 0;
}

static ci_region region_of(double cr)
{
    return isfinite(cr) ? ci_region_of(cr) : CI_REGION_COLLAPSE;
}

void fc_line_by_region(strbuf *b, const plot_area *a, const double *x, const double *y,
                       const double *cr, int n, const char *colour)
{
    static const char *const dash[3] = {NULL, "2 3", "7 4"};
    int i = 0;
    while (i + 1 < n) {
        ci_region r = region_of(cr[i]);
        int j = i + 1;
        while (j + 1 < n && region_of(cr[j]) == r)
            j++;
        plot_style s = {colour, 2.0, dash[r]};
        plot_line(b, a, x + i, y + i, j - i + 1, s);
        i = j;
    }
}
