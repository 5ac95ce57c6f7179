/*
 * svg_history.c - the picture of a solve answer, drawn with plot.h: four
 * panels stacked over one time axis (u0, u0', f, P), each with linear axes
 * and round ticks, the contact intervals shaded, the C_R moment a dashed
 * vertical line, the primary peak a circle on P, the linear solution
 * dashed beside another model's; the title names the model, the
 * parameters and C_R, a legend and a caption (the SI input of a physical
 * request) lie below, each placed by the height the one before used.
 */
#include "svg_history.h"

#include "plot.h"
#include "response.h"
#include "strbuf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W       760.0
#define MARGIN  20.0
#define LEFT    90.0
#define RIGHT   24.0
#define PANEL_H 140.0
#define GAP     26.0
#define N_PANEL 4
#define BLUE    "#1f4e9c"
#define RED     "#a3231a"
#define CONTACT "#e6e6f2"

static const plot_style model_style = {BLUE, 1.6, NULL};
static const plot_style linear_style = {"#666", 1.2, "6 4"};
static const plot_style cr_style = {RED, 1.0, "4 3"};

/* One series of an answer in plotted units: t * xs against y * ys. */
typedef struct {
    const double *t, *y;
    int n;
} history_series;

/* The y range of the series (the linear one too), padded, zero included. */
static void y_range(plot_area *a, double ys, history_series s, history_series lin)
{
    double lo = 0.0, hi = 0.0;
    for (int i = 0; i < s.n; i++)
        if (isfinite(s.y[i]))
            lo = fmin(lo, s.y[i] * ys), hi = fmax(hi, s.y[i] * ys);
    for (int i = 0; lin.y && i < lin.n; i++)
        if (isfinite(lin.y[i]))
            lo = fmin(lo, lin.y[i] * ys), hi = fmax(hi, lin.y[i] * ys);
    plot_pad_range(&lo, &hi, 0.06, PLOT_LINEAR);
    a->y_lo = lo;
    a->y_hi = hi;
}

/* The series scaled by xs and ys, as one line in style st. */
static void series(strbuf *b, const plot_area *a, history_series s, double xs, double ys,
                   plot_style st)
{
    if (s.n < 1)
        return;
    double *x = malloc(2 * (size_t)s.n * sizeof *x);
    if (!x) {
        b->fail = 1;
        return;
    }
    double *y = x + s.n;
    for (int i = 0; i < s.n; i++) {
        x[i] = s.t[i] * xs;
        y[i] = s.y[i] * ys;
    }
    plot_line(b, a, x, y, s.n, st);
    free(x);
}

/* The contact runs of r shaded across the area. */
static void contact_bands(strbuf *b, const plot_area *a, const ci_result *r, double xs)
{
    for (int i = 0; i < r->n_hist;) {
        if (!r->h_contact[i]) {
            i++;
            continue;
        }
        int j = i;
        while (j + 1 < r->n_hist && r->h_contact[j + 1])
            j++;
        plot_band_x(b, a, r->h_tau[i] * xs, r->h_tau[j] * xs, CONTACT);
        i = j + 1;
    }
}

/* The linear solution of the same scene over the same time, for comparison
   (0 when the answer is the linear model's or it cannot be had). */
static int linear_beside(const hd_solve_req *req, const ci_result *res, ci_result *lin)
{
    if (res->model == CI_MODEL_LINEAR)
        return 0;
    ci_options o;
    ci_options_default(&o);
    o.history = res->n_hist;
    o.tau_end = res->tau_end;
    return ci_solve(CI_MODEL_LINEAR, &req->params, &o, lin, NULL) == CI_OK && lin->n_hist >= 2;
}

/* What the panels share: the answer, the linear one (NULL when none), the
   time factor and whether the axes are SI. */
typedef struct {
    const ci_result *r, *lin;
    double xs;
    int si;
} history_view;

/* Panel k (series s) in area a, with its y axis titled label. */
static void panel(strbuf *b, plot_area *a, const history_view *v, hd_series s, double ys,
                  const char *label)
{
    const ci_result *r = v->r;
    history_series hs = {r->h_tau, hd_series_data(r, s), r->n_hist};
    history_series ls = {NULL, NULL, 0};
    if (v->lin)
        ls = (history_series){v->lin->h_tau, hd_series_data(v->lin, s), v->lin->n_hist};
    y_range(a, ys, hs, ls);
    sb_printf(b, "<g class=\"panel\" id=\"%s\">\n", hd_series_name(s));
    contact_bands(b, a, r, v->xs);
    plot_zero_lines(b, a);
    plot_clip_begin(b, a);
    if (r->cr_found)
        plot_vline(b, a, r->tau_cr * v->xs, cr_style);
    if (v->lin)
        series(b, a, ls, v->xs, ys, linear_style);
    series(b, a, hs, v->xs, ys, model_style);
    plot_clip_end(b);
    if (s == HD_S_P && r->peak_load_primary > 0.0)
        plot_marker_at(b, plot_px(a, r->tau_peak_primary * v->xs),
                       plot_py(a, -r->peak_load_primary * ys), PLOT_MARK_CIRCLE, RED);
    plot_frame(b, a);
    plot_y_axis(b, a, label);
    sb_puts(b, "</g>\n");
}

/* The four panels from top, the time axis under the last: returns the
   bottom of the last panel's area. */
static double panels(strbuf *b, const hd_solve_req *req, const history_view *v, double top)
{
    static const hd_series ser[N_PANEL] = {HD_S_u0, HD_S_du0, HD_S_f, HD_S_P};
    static const char *const nd[N_PANEL] = {"u0", "u0'", "f / r", "P / P_E"};
    static const char *const si_l[N_PANEL] = {"u0 (mm)", "u0' (m/s)", "f (mm)", "P (kN)"};
    static const double si_unit[N_PANEL] = {1e3, 1.0, 1e3, 1e-3}; /* m -> mm, N -> kN */
    const ci_result *r = v->r;
    plot_area a = {0};
    plot_group_begin(b, "plot");
    for (int k = 0; k < N_PANEL; k++) {
        a = (plot_area){LEFT,
                        top + k * (PANEL_H + GAP),
                        W - LEFT - RIGHT,
                        PANEL_H,
                        0.0,
                        r->h_tau[r->n_hist - 1] * v->xs,
                        0.0,
                        1.0,
                        PLOT_LINEAR,
                        PLOT_LINEAR,
                        k};
        double ys = v->si ? hd_series_scale(&req->scales, ser[k]) * si_unit[k] : 1.0;
        panel(b, &a, v, ser[k], ys, v->si ? si_l[k] : nd[k]);
    }
    plot_x_axis(b, &a, v->si ? "time t (ms)" : "time tau");
    plot_group_end(b);
    return a.y + a.h;
}

/* The legend from top: returns its height. */
static double legend(strbuf *b, const history_view *v, double top)
{
    plot_key k[5] = {
        {ci_model_name(v->r->model), model_style, PLOT_MARK_NONE, NULL},
        {"in contact", {NULL, 0, NULL}, PLOT_MARK_NONE, CONTACT},
        {"C_R moment", cr_style, PLOT_MARK_NONE, NULL},
        {"primary peak", {RED, PLOT_NO_LINE, NULL}, PLOT_MARK_CIRCLE, NULL},
        {"linear solution", linear_style, PLOT_MARK_NONE, NULL},
    };
    return plot_legend(b, MARGIN, top, W - 2 * MARGIN, 11, k, v->lin ? 5 : 4);
}

/* The caption from top: the samples, and the SI input of a physical
   request; returns its height. */
static double caption(strbuf *b, const hd_solve_req *req, const ci_result *r, double top)
{
    char l[2][320];
    snprintf(l[0], sizeof l[0],
             "%d samples up to tau = %g; shaded: the mass in contact with the column end; the C_R "
             "moment %s.",
             r->n_hist, r->h_tau[r->n_hist - 1], r->cr_found ? "dashed red" : "not reached");
    int n = 1;
    if (req->physical) {
        const ci_physical *x = &req->phys;
        snprintf(l[1], sizeof l[1],
                 "E %g GPa, rho %g kg/m^3, A %g mm^2, L %g m, mass %g kg, v0 %g m/s, angle %g "
                 "deg, imperfection %g mm",
                 x->E * 1e-9, x->rho, x->A * 1e6, x->L, x->mass, x->v0, x->angle_deg,
                 x->imperfection * 1e3);
        n = 2;
    }
    const char *lines[2] = {l[0], l[1]};
    return plot_caption(b, MARGIN, top, W - 2 * MARGIN, 11, lines, n);
}

/* The one-line picture of a run that stopped at its start. */
static char *no_history(const ci_result *r)
{
    strbuf b = STRBUF_INIT;
    char t[200];
    snprintf(t, sizeof t, "%s: the run ended at tau = %g, no history to draw",
             ci_model_name(r->model), r->tau_end);
    double h = plot_title(&b, MARGIN, MARGIN, W - 2 * MARGIN, 14, t);
    return plot_document(&b, W, h + 2 * MARGIN, t);
}

char *svg_history(const hd_solve_req *req, const ci_result *r)
{
    if (r->n_hist < 2 || !(r->h_tau[r->n_hist - 1] > 0.0)) /* a run stopped at its start */
        return no_history(r);
    ci_result lin;
    memset(&lin, 0, sizeof lin);
    int has_lin = linear_beside(req, r, &lin);
    const ci_params *p = &req->params;
    const history_view v = {r, has_lin ? &lin : NULL,
                            req->physical ? req->scales.time_s * 1e3 : 1.0, req->physical};
    char title[256];
    snprintf(title, sizeof title, "%s: m = %g, v = %g, e = %g, alpha = %g, N = %d; C_R = %.4g (%s)",
             ci_model_name(r->model), p->m, p->v, p->e, p->alpha, p->N, r->cr_raw,
             ci_region_name(r->region));
    strbuf b = STRBUF_INIT;
    sb_reserve(&b, 8192 + (size_t)r->n_hist * 4 * 16 * (has_lin ? 2 : 1));
    double y = MARGIN + plot_title(&b, MARGIN, MARGIN, W - 2 * MARGIN, 14, title) + 14;
    y = panels(&b, req, &v, y) + 50;
    y += legend(&b, &v, y) + 8;
    y += caption(&b, req, r, y) + MARGIN;
    if (has_lin)
        ci_result_free(&lin);
    return plot_document(&b, W, y, title);
}
