/*
 * svg_history.c - the picture of a solve answer: four panels stacked over
 * one time axis (u0, u0', f, P), each with linear axes and round ticks,
 * the contact intervals shaded, the C_R moment a dashed vertical line, the
 * primary peak a circle on P, the linear solution dashed beside another
 * model's; the caption names the model and the parameters.
 */
#include "svg_history.h"

#include "response.h"
#include "strbuf.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define W       760.0
#define LEFT    90.0
#define RIGHT   24.0
#define TOP     44.0
#define PANEL_H 140.0
#define GAP     26.0
#define N_PANEL 4

/* One panel: its place, its data range and the factors to SI (1 when
   nondimensional). */
typedef struct {
    double y0, h;  /* top and height, px */
    double lo, hi; /* y range */
    double t0, t1; /* x range */
    double xs, ys; /* x and y factors of the plotted values */
} panel;

static double px(const panel *p, double t)
{
    return LEFT + (W - LEFT - RIGHT) * (t * p->xs - p->t0) / (p->t1 - p->t0);
}

static double py(const panel *p, double y)
{
    return p->y0 + p->h * (p->hi - y * p->ys) / (p->hi - p->lo);
}

/* A round step for about n ticks over span. */
static double tick_step(double span, int n)
{
    double raw = span / n, e = pow(10.0, floor(log10(raw))), f = raw / e;
    return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * e;
}

/* The y range of a series (the linear one too), padded, zero included. */
static void y_range(panel *p, const double *a, int na, const double *b, int nb)
{
    double lo = 0.0, hi = 0.0;
    for (int i = 0; i < na; i++)
        if (isfinite(a[i]))
            lo = fmin(lo, a[i] * p->ys), hi = fmax(hi, a[i] * p->ys);
    for (int i = 0; b && i < nb; i++)
        if (isfinite(b[i]))
            lo = fmin(lo, b[i] * p->ys), hi = fmax(hi, b[i] * p->ys);
    if (!(hi > lo))
        hi = lo + 1.0;
    double pad = 0.06 * (hi - lo);
    p->lo = lo - pad;
    p->hi = hi + pad;
}

static void series(strbuf *b, const panel *p, const double *t, const double *y, int n,
                   const char *style)
{
    sb_printf(b, "<polyline fill=\"none\" %s points=\"", style);
    for (int i = 0; i < n; i++)
        if (isfinite(t[i] * p->xs) && isfinite(y[i]) && t[i] * p->xs <= p->t1)
            sb_printf(b, "%.2f,%.2f ", px(p, t[i]), py(p, y[i]));
    sb_puts(b, "\"/>\n");
}

/* The panel's frame, y ticks and label, and its shaded contact intervals. */
static void frame(strbuf *b, const panel *p, const ci_result *r, const char *label)
{
    const double x0 = LEFT, x1 = W - RIGHT;
    for (int i = 0; i < r->n_hist;) { /* contact runs */
        if (!r->h_contact[i]) {
            i++;
            continue;
        }
        int j = i;
        while (j + 1 < r->n_hist && r->h_contact[j + 1])
            j++;
        double a = px(p, r->h_tau[i]), c = px(p, r->h_tau[j]);
        sb_printf(b,
                  "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"#e6e6f2\"/>\n",
                  a, p->y0, fmax(c - a, 0.5), p->h);
        i = j + 1;
    }
    sb_printf(b,
              "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" "
              "stroke=\"#333\"/>\n",
              x0, p->y0, x1 - x0, p->h);
    double st = tick_step(p->hi - p->lo, 4);
    for (double y = ceil(p->lo / st) * st; y <= p->hi; y += st) {
        double yy = p->y0 + p->h * (p->hi - y) / (p->hi - p->lo);
        sb_printf(b, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#333\"/>\n",
                  x0 - 4, yy, x0, yy);
        sb_printf(b, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"10\" text-anchor=\"end\">%g</text>\n",
                  x0 - 6, yy + 3.5, fabs(y) < 1e-12 * st ? 0.0 : y);
    }
    if (p->lo < 0.0 && p->hi > 0.0) { /* the zero line */
        double yz = p->y0 + p->h * p->hi / (p->hi - p->lo);
        sb_printf(b,
                  "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#999\" "
                  "stroke-width=\"0.5\"/>\n",
                  x0, yz, x1, yz);
    }
    sb_printf(b,
              "<text x=\"18\" y=\"%.2f\" font-size=\"12\" transform=\"rotate(-90 18 %.2f)\" "
              "text-anchor=\"middle\">%s</text>\n",
              p->y0 + p->h / 2, p->y0 + p->h / 2, label);
}

/* The time axis under the last panel. */
static void time_axis(strbuf *b, const panel *p, int si)
{
    double st = tick_step(p->t1 - p->t0, 8), y = p->y0 + p->h;
    for (double t = ceil(p->t0 / st) * st; t <= p->t1 * (1 + 1e-12); t += st) {
        double x = LEFT + (W - LEFT - RIGHT) * (t - p->t0) / (p->t1 - p->t0);
        sb_printf(b, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#333\"/>\n", x,
                  y, x, y + 4);
        sb_printf(b,
                  "<text x=\"%.2f\" y=\"%.2f\" font-size=\"10\" text-anchor=\"middle\">%g</text>\n",
                  x, y + 15, t);
    }
    sb_printf(b, "<text x=\"%.1f\" y=\"%.2f\" font-size=\"12\" text-anchor=\"middle\">%s</text>\n",
              LEFT + (W - LEFT - RIGHT) / 2, y + 32, si ? "time t (ms)" : "time tau");
}

/* The linear solution of the same scene over the same time, for comparison
   (NULL when the answer is the linear model's or it cannot be had). */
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

static void caption(strbuf *b, const hd_solve_req *req, const ci_result *r, double y, int has_lin)
{
    const ci_params *p = &req->params;
    sb_printf(b,
              "<text x=\"%.1f\" y=\"24\" font-size=\"14\" text-anchor=\"middle\">%s: m = %g, v = "
              "%g, e = %g, alpha = %g, N = %d; C_R = %.4g (%s)</text>\n",
              W / 2, ci_model_name(r->model), p->m, p->v, p->e, p->alpha, p->N, r->cr_raw,
              ci_region_name(r->region));
    sb_printf(
        b,
        "<text x=\"%.1f\" y=\"%.2f\" font-size=\"11\"><tspan fill=\"#1f4e9c\">&#8212; %s</tspan>"
        "%s   <tspan fill=\"#8c8cb4\">&#9646; in contact</tspan>   <tspan "
        "fill=\"#a3231a\">- - C_R moment   o primary peak</tspan></text>\n",
        LEFT, y, ci_model_name(r->model),
        has_lin ? "   <tspan fill=\"#666\">- - linear solution</tspan>" : "");
    if (req->physical) {
        const ci_physical *x = &req->phys;
        sb_printf(b,
                  "<text x=\"%.1f\" y=\"%.2f\" font-size=\"11\">E %g GPa, rho %g kg/m^3, A %g "
                  "mm^2, L %g m, mass %g kg, v0 %g m/s, angle %g deg, imperfection %g mm</text>\n",
                  LEFT, y + 15, x->E * 1e-9, x->rho, x->A * 1e6, x->L, x->mass, x->v0, x->angle_deg,
                  x->imperfection * 1e3);
    }
}

char *svg_history(const hd_solve_req *req, const ci_result *r)
{
    static const hd_series ser[N_PANEL] = {HD_S_u0, HD_S_du0, HD_S_f, HD_S_P};
    static const char *const nd[N_PANEL] = {"u0", "u0'", "f / r", "P / P_E"};
    static const char *const si_l[N_PANEL] = {"u0 (mm)", "u0' (m/s)", "f (mm)", "P (kN)"};
    static const double si_unit[N_PANEL] = {1e3, 1.0, 1e3, 1e-3}; /* m -> mm, N -> kN */
    const int si = req->physical;
    const ci_scales *sc = &req->scales;
    if (r->n_hist < 2 || !(r->h_tau[r->n_hist - 1] > 0.0)) { /* a run stopped at its start */
        strbuf e = STRBUF_INIT;
        sb_printf(&e,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"60\" "
                  "font-family=\"sans-serif\"><text x=\"20\" y=\"35\" font-size=\"14\">%s: "
                  "the run ended at tau = %g, no history to draw</text></svg>\n",
                  W, ci_model_name(r->model), r->tau_end);
        return sb_finish(&e);
    }
    ci_result lin;
    memset(&lin, 0, sizeof lin);
    int has_lin = linear_beside(req, r, &lin);
    strbuf b = STRBUF_INIT;
    const double H = TOP + N_PANEL * PANEL_H + (N_PANEL - 1) * GAP + 44 + (si ? 40 : 26);
    sb_reserve(&b, 8192 + (size_t)r->n_hist * 4 * 16 * (has_lin ? 2 : 1));
    sb_printf(&b,
              "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
              "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n<rect width=\"100%%\" "
              "height=\"100%%\" fill=\"white\"/>\n",
              W, H, W, H);
    const double xs = si ? sc->time_s * 1e3 : 1.0;
    panel last = {0};
    for (int k = 0; k < N_PANEL; k++) {
        const double *y = hd_series_data(r, ser[k]);
        panel p = {TOP + k * (PANEL_H + GAP),
                   PANEL_H,
                   0,
                   0,
                   0.0,
                   r->h_tau[r->n_hist - 1] * xs,
                   xs,
                   si ? hd_series_scale(sc, ser[k]) * si_unit[k] : 1.0};
        y_range(&p, y, r->n_hist, has_lin ? hd_series_data(&lin, ser[k]) : NULL, lin.n_hist);
        sb_printf(&b, "<g class=\"panel\" id=\"%s\">\n", hd_series_name(ser[k]));
        frame(&b, &p, r, si ? si_l[k] : nd[k]);
        if (r->cr_found)
            sb_printf(&b,
                      "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#a3231a\" "
                      "stroke-dasharray=\"4 3\"/>\n",
                      px(&p, r->tau_cr), p.y0, px(&p, r->tau_cr), p.y0 + p.h);
        if (has_lin)
            series(&b, &p, lin.h_tau, hd_series_data(&lin, ser[k]), lin.n_hist,
                   "stroke=\"#666\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\"");
        series(&b, &p, r->h_tau, y, r->n_hist, "stroke=\"#1f4e9c\" stroke-width=\"1.6\"");
        if (ser[k] == HD_S_P && r->peak_load_primary > 0.0)
            sb_printf(&b,
                      "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"4\" fill=\"none\" stroke=\"#a3231a\" "
                      "stroke-width=\"1.5\"/>\n",
                      px(&p, r->tau_peak_primary), py(&p, -r->peak_load_primary));
        sb_puts(&b, "</g>\n");
        last = p;
    }
    time_axis(&b, &last, si);
    caption(&b, req, r, last.y0 + last.h + 54, has_lin);
    sb_puts(&b, "</svg>\n");
    if (has_lin)
        ci_result_free(&lin);
    return sb_finish(&b);
}
