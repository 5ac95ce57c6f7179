/*
 * panels.h - the layout the history figures share (Figs. 2, 3, 4-7, 13, 15):
 * a title, a grid of plot areas (each with its name, axes, shaded
 * intervals and curves), a legend and a caption, stacked with the heights
 * they take so that nothing overlaps or runs off the picture.  Each part
 * is its own SVG group: <g class="title">, one <g class="plot"> per area,
 * and the legend and caption groups of plot_legend and plot_caption
 * (server/plot.h).
 *
 * panels_history() builds the areas from solve histories (u0, u0', f, P
 * against tau, docs/model.md "What a solve reports"), one curve per result
 * in every area.  No global state.
 */
#ifndef COLIMPACT_PANELS_H
#define COLIMPACT_PANELS_H

#include "colimpact/colimpact.h"
#include "plot.h"
#include "strbuf.h"

/* One curve: n points (x, y), drawn in style s. */
typedef struct {
    const double *x, *y;
    int n;
    plot_style s;
} panel_curve;

/* One plot area: its name (above it), axis titles, the x range (the y
   range follows the curves inside it, zero included, padded), the curves
   and the intervals [start, end] of band shaded in band_fill. */
typedef struct {
    const char *name;
    const char *x_title, *y_title;
    double x_lo, x_hi;
    const panel_curve *c;
    int n_c;
    const ci_contact *band;
    int n_band;
    const char *band_fill;
    const double *vx; /* thin dashed vertical lines at these x (phase ends), or NULL */
    int n_vx;
} panel_def;

/* The figure: width px, title, the areas in rows of cols, each area
   area_h px high, the legend keys and the caption lines. */
typedef struct {
    double width, area_h;
    const char *title;
    const panel_def *p;
    int n_p, cols;
    const plot_key *keys;
    int n_keys;
    const char *const *caption;
    int n_caption;
} panel_layout;

/* Appends the whole SVG document of the layout to svg. */
void panels_draw(strbuf *svg, const panel_layout *lay);

/* The quantities a history area shows. */
typedef enum { PANEL_U0 = 0, PANEL_DU0, PANEL_F, PANEL_P } panel_kind;

/* One result drawn in every area: its history, legend label and style. */
typedef struct {
    const ci_result *r;
    const char *label;
    plot_style style;
} panel_series;

/* A figure of histories against tau over [0, tau_hi]: the areas kinds (in
   rows of two when there are four, else one column), one curve per series
   in each, the contact intervals of series[shade] shaded (shade < 0: none)
   and named shade_label in the legend, thin dashed lines at the n_vx
   values of vx in every area (NULL: none). */
typedef struct {
    const char *title;
    const panel_kind *kinds;
    int n_kinds;
    double tau_hi;
    const panel_series *s;
    int n_s, shade;
    const char *shade_label;
    const double *vx;
    int n_vx;
    const char *const *caption;
    int n_caption;
} panel_history;

/* Appends the SVG document of the history figure; 0, or -1 when a series
   has no history (nothing is appended then). */
int panels_history(strbuf *svg, const panel_history *h);

/* pi (M_PI is not C11). */
#define PANEL_PI 3.14159265358979323846

/* The fill of shaded contact intervals. */
#define PANEL_CONTACT_FILL "#e4e4ee"

/* The value of the history series (x, y) of n samples at x = t (linear
   interpolation, clamped at the ends; x increasing). */
double panels_at(const double *x, const double *y, int n, double t);

#endif
