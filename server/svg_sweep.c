/*
 * svg_sweep.c - the picture of a sweep answer (svg_sweep.h): two panels
 * over the swept axis, C_R raw above and the primary peak load below, the
 * points' regions shaded along the axis, then the legend and the caption,
 * laid out with the heights plot.h's functions return.
 */
#include "svg_sweep.h"

#include "plot.h"
#include "strbuf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W         760.0
#define LEFT      80.0
#define RIGHT     24.0
#define TOP       48.0
#define PANEL_H   190.0
#define PANEL_GAP 36.0 /* under the upper panel: its tick labels */
#define AXIS_H    46.0 /* under the lower panel: tick labels and the axis title */
#define TEXT_SIZE 11.0
#define MAX_DOTS  60 /* more points than this: lines without dots */

#define LIN_COLOUR   "#7f7f7f"
#define LEVEL_COLOUR "#999999"
#define MARK_COLOUR  "#000000"
#define LEVEL_DASH   "4 3"

static const char *const region_fill[3] = {"#cfe8cf", "#fbe3b4", "#f4c7c3"};

/* The sweep in the axis's order, for drawing.  Arrays of n, NaN where a
   point has no answer. */
typedef struct {
    const svg_sweep_in *in;
    int n;
    const ci_sweep_point **p; /* the points sorted along the axis */
    double *x, *u;            /* the swept value; u its position (log10 x on a log axis) */
    double *cr, *load, *lin;  /* C_R raw, primary peak and the linear one (SI: kN) */
    int n_ok, n_model[CI_MODEL_FE + 1];
    int has_lin; /* a point answered by a model other than linear */
    plot_scale xs;
    double x_lo, x_hi;
} sweep_pic;

typedef struct {
    double x;
    int i;
} order;

static int by_x(const void *a, const void *b)
{
    const order *p = a, *q = b;
    return (p->x > q->x) - (p->x < q->x);
}

static double value_of(const svg_sweep_in *in, int i)
{
    if (in->si)
        return in->si[i];
    return in->vary == CI_VARY_M ? in->pts[i].m : in->pts[i].v;
}

/* The axis: log when the values span more than a decade or were asked
   log-spaced (all > 0), else linear; its range padded. */
static void x_axis_of(sweep_pic *s)
{
    double lo = s->x[0], hi = s->x[s->n - 1];
    s->xs = lo > 0.0 && (s->in->log_spaced || hi > 10.0 * lo) ? PLOT_LOG : PLOT_LINEAR;
    if (s->xs == PLOT_LOG) { /* 4 % of the span in decades each side, not whole decades */
        double d = hi > lo ? 0.04 * log10(hi / lo) : 0.3;
        lo /= pow(10.0, d);
        hi *= pow(10.0, d);
    } else
        plot_pad_range(&lo, &hi, 0.04, s->xs);
    s->x_lo = lo;
    s->x_hi = hi;
    for (int k = 0; k < s->n; k++)
        s->u[k] = s->xs == PLOT_LOG ? log10(s->x[k]) : s->x[k];
}

static void pic_fill(sweep_pic *s, const order *o)
{
    const svg_sweep_in *in = s->in;
    const double k = in->si ? in->load_N / 1e3 : 1.0; /* P_E -> kN */
    for (int j = 0; j < s->n; j++) {
        const ci_sweep_point *p = &in->pts[o[j].i];
        s->p[j] = p;
        s->x[j] = o[j].x;
        s->cr[j] = s->load[j] = s->lin[j] = NAN;
        if (p->status != CI_OK)
            continue;
        s->cr[j] = p->cr_raw;
        s->load[j] = p->peak_load_primary * k;
        s->lin[j] = p->linear_peak_load * k;
        s->n_ok++;
        if ((unsigned)p->model <= CI_MODEL_FE)
            s->n_model[p->model]++;
        if (p->model != CI_MODEL_LINEAR)
            s->has_lin = 1;
    }
}

static int pic_init(sweep_pic *s, const svg_sweep_in *in)
{
    memset(s, 0, sizeof *s);
    s->in = in;
    s->n = in->n;
    const size_t n = (size_t)in->n;
    order *o = malloc(n * sizeof *o);
    double *d = malloc(5 * n * sizeof *d);
    s->p = malloc(n * sizeof *s->p);
    if (!o || !d || !s->p) {
        free(o);
        free(d);
        free(s->p);
        return -1;
    }
    s->x = d;
    s->u = d + n;
    s->cr = d + 2 * n;
    s->load = d + 3 * n;
    s->lin = d + 4 * n;
    for (int i = 0; i < in->n; i++)
        o[i] = (order){value_of(in, i), i};
    qsort(o, n, sizeof *o, by_x); /* n >= 1 */
    pic_fill(s, o);
    free(o);
    x_axis_of(s);
    return 0;
}

static void pic_free(sweep_pic *s)
{
    free(s->x);
    free(s->p);
}

/* The data value of axis position u. */
static double x_at(const sweep_pic *s, double u)
{
    return s->xs == PLOT_LOG ? pow(10.0, u) : u;
}

/* The edge between sorted points k-1 and k (0 and n: half a spacing
   outside; a single point's band fills the area). */
static double edge(const sweep_pic *s, int k)
{
    const double *u = s->u;
    if (s->n == 1)
        return k == 0 ? -INFINITY : INFINITY;
    if (k == 0)
        return x_at(s, u[0] - (u[1] - u[0]) / 2);
    if (k == s->n)
        return x_at(s, u[k - 1] + (u[k - 1] - u[k - 2]) / 2);
    return x_at(s, (u[k - 1] + u[k]) / 2);
}

/* Each run of answered points of one region shaded in its colour. */
static void region_bands(strbuf *b, const sweep_pic *s, const plot_area *a)
{
    for (int k = 0; k < s->n;) {
        if (s->p[k]->status != CI_OK) {
            k++;
            continue;
        }
        int j = k;
        while (j + 1 < s->n && s->p[j + 1]->status == CI_OK &&
               s->p[j + 1]->region == s->p[k]->region)
            j++;
        unsigned r = (unsigned)s->p[k]->region;
        plot_band_x(b, a, edge(s, k), edge(s, j + 1), region_fill[r < 3 ? r : 0]);
        k = j + 1;
    }
}

/* The marker that says which model answered a point (model auto). */
static plot_marker model_marker(ci_model m)
{
    return m == CI_MODEL_FE       ? PLOT_MARK_TRIANGLE
           : m == CI_MODEL_LINEAR ? PLOT_MARK_SQUARE
                                  : PLOT_MARK_CIRCLE;
}

/* A point without an answer: a cross across the middle of its gap. */
static void gap_marks(strbuf *b, const sweep_pic *s, const plot_area *a)
{
    for (int k = 0; k < s->n; k++)
        if (s->p[k]->status != CI_OK)
            plot_marker_at(b, plot_px(a, s->x[k]), a->y + a->h / 2, PLOT_MARK_CROSS, MARK_COLOUR);
}

/* The points of a series: per point the model that answered (auto), or
   dots when there are few. */
static void point_marks(strbuf *b, const sweep_pic *s, const plot_area *a, const double *y,
                        const char *colour, int models)
{
    for (int k = 0; k < s->n; k++) {
        if (!isfinite(y[k]))
            continue;
        if (models)
            plot_marker_at(b, plot_px(a, s->x[k]), plot_py(a, y[k]), model_marker(s->p[k]->model),
                           MARK_COLOUR);
        else if (s->n <= MAX_DOTS)
            plot_marker_at(b, plot_px(a, s->x[k]), plot_py(a, y[k]), PLOT_MARK_DOT, colour);
    }
}

/* The range [*lo, *hi] of the finite values of y (and z), 0 included. */
static void y_range(const sweep_pic *s, const double *y, const double *z, double *lo, double *hi)
{
    *lo = 0.0;
    *hi = 0.0;
    for (int k = 0; k < s->n; k++) {
        if (isfinite(y[k]))
            *lo = fmin(*lo, y[k]), *hi = fmax(*hi, y[k]);
        if (z && isfinite(z[k]))
            *lo = fmin(*lo, z[k]), *hi = fmax(*hi, z[k]);
    }
}

static const char *x_title(const sweep_pic *s)
{
    if (s->in->si)
        return s->in->vary == CI_VARY_M ? "attached mass (kg)" : "impact speed v0 (m/s)";
    return s->in->vary == CI_VARY_M ? "mass parameter m" : "velocity parameter v";
}

/* The upper panel: C_R raw, the levels 0.98 and 0 faint. */
static void panel_cr(strbuf *b, const sweep_pic *s, plot_area *a)
{
    double lo, hi;
    y_range(s, s->cr, NULL, &lo, &hi);
    hi = fmax(hi, 1.0);
    plot_pad_range(&lo, &hi, 0.05, PLOT_LINEAR);
    a->y_lo = lo;
    a->y_hi = hi;
    const plot_style level = {LEVEL_COLOUR, 0.8, LEVEL_DASH};
    const plot_style line = {plot_colour(0), 1.6, NULL};
    sb_puts(b, "<g class=\"plot\" id=\"cr\">\n");
    region_bands(b, s, a);
    plot_clip_begin(b, a);
    plot_hline(b, a, 0.98, level);
    plot_hline(b, a, 0.0, level);
    plot_line(b, a, s->x, s->cr, s->n, line);
    point_marks(b, s, a, s->cr, line.colour, s->in->model == CI_MODEL_AUTO);
    gap_marks(b, s, a);
    plot_clip_end(b);
    plot_text(b, a->x + a->w - 4, plot_py(a, 0.98) + 10, 9, "end", "#666", "C_R = 0.98");
    plot_text(b, a->x + a->w - 4, plot_py(a, 0.0) - 3, 9, "end", "#666", "C_R = 0");
    plot_frame(b, a);
    plot_x_axis(b, a, NULL);
    plot_y_axis(b, a, "C_R (raw)");
    sb_puts(b, "</g>\n");
}

/* The lower panel: the primary peak load, the linear prediction dashed
   beside another model's; a log axis when the loads span over 50 x. */
static void panel_load(strbuf *b, const sweep_pic *s, plot_area *a)
{
    const double *lin = s->has_lin ? s->lin : NULL;
    double lo, hi, pos_lo = INFINITY;
    y_range(s, s->load, lin, &lo, &hi);
    for (int k = 0; k < s->n; k++) {
        pos_lo = isfinite(s->load[k]) ? fmin(pos_lo, s->load[k]) : pos_lo;
        pos_lo = lin && isfinite(lin[k]) ? fmin(pos_lo, lin[k]) : pos_lo;
    }
    a->ys = pos_lo > 0.0 && isfinite(pos_lo) && hi > 50.0 * pos_lo ? PLOT_LOG : PLOT_LINEAR;
    if (a->ys == PLOT_LOG)
        lo = pos_lo;
    if (!(hi > lo)) /* no load to draw: the range of a unit load */
        hi = lo + 1.0;
    plot_pad_range(&lo, &hi, 0.05, a->ys);
    a->y_lo = lo;
    a->y_hi = hi;
    const plot_style line = {plot_colour(1), 1.6, NULL};
    sb_puts(b, "<g class=\"plot\" id=\"peak_load\">\n");
    region_bands(b, s, a);
    plot_clip_begin(b, a);
    plot_zero_lines(b, a);
    if (lin)
        plot_line(b, a, s->x, lin, s->n, (plot_style){LIN_COLOUR, 1.2, "6 4"});
    plot_line(b, a, s->x, s->load, s->n, line);
    point_marks(b, s, a, s->load, line.colour, 0);
    gap_marks(b, s, a);
    plot_clip_end(b);
    plot_frame(b, a);
    plot_x_axis(b, a, x_title(s));
    plot_y_axis(b, a, s->in->si ? "primary peak load (kN)" : "primary peak load / P_E");
    sb_puts(b, "</g>\n");
}

/* The legend's keys into k (room for 12): returns their count. */
static int legend_keys(const sweep_pic *s, plot_key *k, char labels[][48])
{
    static const char *const region_label[3] = {"linear region", "transition region",
                                                "collapse region"};
    const int dots = s->n <= MAX_DOTS;
    const int models = s->in->model == CI_MODEL_AUTO;
    int n = 0;
    k[n++] = (plot_key){"C_R (raw)",
                        {plot_colour(0), 1.6, NULL},
                        dots && !models ? PLOT_MARK_DOT : PLOT_MARK_NONE,
                        NULL};
    k[n++] = (plot_key){"primary peak load",
                        {plot_colour(1), 1.6, NULL},
                        dots ? PLOT_MARK_DOT : PLOT_MARK_NONE,
                        NULL};
    if (s->has_lin)
        k[n++] = (plot_key){"linear prediction", {LIN_COLOUR, 1.2, "6 4"}, PLOT_MARK_NONE, NULL};
    k[n++] = (plot_key){"C_R = 0.98 and 0", {LEVEL_COLOUR, 0.8, LEVEL_DASH}, PLOT_MARK_NONE, NULL};
    int shown[3] = {0, 0, 0}; /* a region's swatch only where it is shaded */
    for (int i = 0; i < s->n; i++)
        if (s->p[i]->status == CI_OK && (unsigned)s->p[i]->region < 3)
            shown[s->p[i]->region] = 1;
    for (int r = 0; r < 3; r++)
        if (shown[r])
            k[n++] = (plot_key){region_label[r], {NULL, 0, NULL}, PLOT_MARK_NONE, region_fill[r]};
    for (int m = 0; models && m <= CI_MODEL_FE; m++) {
        if (!s->n_model[m])
            continue;
        snprintf(labels[m], 48, "answered by %s", ci_model_name((ci_model)m));
        k[n++] = (plot_key){labels[m], {NULL, 0, NULL}, model_marker((ci_model)m), NULL};
    }
    if (s->n_ok < s->n)
        k[n++] = (plot_key){"no answer (gap)", {NULL, 0, NULL}, PLOT_MARK_CROSS, NULL};
    return n;
}

/* The model line of the caption: the model asked for, the points, and with
   auto how many each model answered. */
static void model_line(strbuf *t, const sweep_pic *s)
{
    const svg_sweep_in *in = s->in;
    sb_printf(
        t, "Model %s; %d point%s along %s", ci_model_name(in->model), s->n, s->n == 1 ? "" : "s",
        in->si ? (in->vary == CI_VARY_M ? "mass" : "v0") : (in->vary == CI_VARY_M ? "m" : "v"));
    if (s->n_ok < s->n)
        sb_printf(t, ", %d without an answer (gaps)", s->n - s->n_ok);
    if (in->model == CI_MODEL_AUTO && s->n_ok > 0) {
        const char *sep = "; chosen per point:";
        for (int m = 0; m <= CI_MODEL_FE; m++) {
            if (!s->n_model[m])
                continue;
            sb_printf(t, "%s %s at %d", sep, ci_model_name((ci_model)m), s->n_model[m]);
            sep = ",";
        }
    }
    sb_putc(t, '.');
    sb_putc(t, '\0');
}

/* The fixed nondimensional parameters (derived, for SI input). */
static void params_line(strbuf *t, const sweep_pic *s)
{
    const svg_sweep_in *in = s->in;
    const ci_params *p = in->base;
    sb_puts(t, in->si ? "Nondimensional (derived):" : "Fixed:");
    if (in->vary != CI_VARY_M)
        sb_printf(t, " m = %.4g,", p->m);
    if (in->vary != CI_VARY_V)
        sb_printf(t, " v = %.4g,", p->v);
    sb_printf(t, " e = %.4g, alpha = %.4g, N = %d", p->e, p->alpha, p->N);
    if (p->eps_E > 0)
        sb_printf(t, ", eps_E = %.4g", p->eps_E);
    sb_putc(t, '.');
    sb_putc(t, '\0');
}

/* The column in SI, the varied quantity left out. */
static void si_line(strbuf *t, const sweep_pic *s)
{
    const ci_physical *x = s->in->phys;
    sb_printf(t, "Column (SI): E = %.4g GPa, rho = %.4g kg/m^3, A = %.4g mm^2, ", x->E * 1e-9,
              x->rho, x->A * 1e6);
    if (x->r > 0)
        sb_printf(t, "r = %.4g mm, ", x->r * 1e3);
    else
        sb_printf(t, "I = %.4g mm^4, ", x->I * 1e12);
    sb_printf(t, "L = %.4g m, N = %d, ", x->L, x->N > 0 ? x->N : 1);
    if (s->in->vary == CI_VARY_V)
        sb_printf(t, "mass = %.4g kg, ", x->mass);
    else
        sb_printf(t, "v0 = %.4g m/s, ", x->v0);
    sb_printf(t, "angle = %.4g deg, imperfection = %.4g mm; loads in kN (P_E = %.4g kN).",
              x->angle_deg, x->imperfection * 1e3, s->in->load_N / 1e3);
    sb_putc(t, '\0');
}

/* The caption's lines into t (NUL-separated), their starts into lines:
   returns their count. */
static int caption_lines(strbuf *t, const sweep_pic *s, const char *lines[3])
{
    size_t at[3];
    int n = 0;
    at[n++] = t->len;
    model_line(t, s);
    at[n++] = t->len;
    params_line(t, s);
    if (s->in->si && s->in->phys) {
        at[n++] = t->len;
        si_line(t, s);
    }
    for (int i = 0; i < n; i++)
        lines[i] = t->s && !t->fail ? t->s + at[i] : "";
    return n;
}

static void title_text(char *t, size_t n, const sweep_pic *s)
{
    snprintf(t, n, "C_R and primary peak load against %s (%s)",
             s->in->si ? (s->in->vary == CI_VARY_M ? "mass" : "v0")
                       : (s->in->vary == CI_VARY_M ? "m" : "v"),
             ci_model_name(s->in->model));
}

/* Everything but the document's head (its height depends on what is
   drawn): returns the height used. */
static double draw(strbuf *b, const sweep_pic *s, const char *title)
{
    const double pw = W - LEFT - RIGHT;
    plot_area cr = {LEFT, TOP, pw, PANEL_H, s->x_lo, s->x_hi, 0, 1, s->xs, PLOT_LINEAR, 1};
    plot_area load = cr;
    load.y = TOP + PANEL_H + PANEL_GAP;
    load.id = 2;
    double size = plot_text_width(title, 15) <= W - 20 ? 15 : 12;
    sb_puts(b, "<g class=\"title\">\n");
    plot_text(b, W / 2, 28, size, "middle", NULL, title);
    sb_puts(b, "</g>\n");
    panel_cr(b, s, &cr);
    panel_load(b, s, &load);
    plot_key keys[12];
    char labels[CI_MODEL_FE + 1][48];
    int nk = legend_keys(s, keys, labels);
    double y = load.y + load.h + AXIS_H;
    y += plot_legend(b, LEFT, y, pw, TEXT_SIZE, keys, nk) + 8;
    strbuf t = STRBUF_INIT;
    const char *lines[3];
    int nl = caption_lines(&t, s, lines);
    y += plot_caption(b, LEFT, y, pw, TEXT_SIZE, lines, nl);
    if (t.fail)
        b->fail = 1;
    sb_free(&t);
    return y + 12;
}

char *svg_sweep(const svg_sweep_in *in)
{
    sweep_pic s;
    if (!in || in->n < 1 || pic_init(&s, in) < 0)
        return NULL;
    char title[160];
    title_text(title, sizeof title, &s);
    strbuf body = STRBUF_INIT, b = STRBUF_INIT;
    sb_reserve(&body, 8192 + (size_t)in->n * 240);
    double H = draw(&body, &s, title);
    pic_free(&s);
    if (body.fail || !body.s) {
        sb_free(&body);
        return NULL;
    }
    sb_reserve(&b, body.len + 512);
    plot_begin(&b, W, ceil(H), title);
    sb_put(&b, body.s, body.len);
    plot_end(&b);
    sb_free(&body);
    return sb_finish(&b);
}
