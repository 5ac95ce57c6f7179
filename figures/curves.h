/*
 * curves.h - what Figs. 8-12 and 14 share (figures/fig_08_09.c,
 * fig_10_11.c, fig_12.c, fig_14.c): first-order sweeps of C_R and of the
 * primary peak (cr_only solves, two threads), where a sampled curve
 * crosses a level, finite element points, and one page layout (title,
 * plot areas, legend, caption stacked by the heights they take, so that
 * nothing overlaps and the picture is as tall as its content).
 */
#ifndef COLIMPACT_FIG_CURVES_H
#define COLIMPACT_FIG_CURVES_H

#include "colimpact/sweep.h"
#include "figures.h"
#include "plot.h"

/* Finite elements per bay of every finite element point (C_R moves
   under 0.01 from here to 64 at the points of Figs. 8 and 9, up to 0.03
   from 8). */
#define FC_FE_ELEMENTS 32

/* n values from lo to hi, evenly spaced in log (lo, hi > 0, n >= 2). */
void fc_logspace(double lo, double hi, int n, double *x);

/* A first-order sweep of base along vary over x[0..n) (cr_only, two
   threads, the default rk4 integrator): out[i] the points.  Returns 0, or
   -1 when the sweep or any point failed. */
int fc_sweep(const ci_params *base, ci_vary vary, const double *x, int n, ci_sweep_point *out);

/* The raw C_R of out[0..n) into cr[]. */
void fc_cr_of(const ci_sweep_point *out, int n, double *cr);

/* Where y[] (sampled at increasing x[] > 0) first crosses level going
   down (from y >= level to y < level) at index >= from, interpolated in
   log x; NaN when it does not. *at (may be NULL): the index after it. */
double fc_cross_down(const double *x, const double *y, int n, double level, int from, int *at);

/* The same going up (from y < level to y >= level). */
double fc_cross_up(const double *x, const double *y, int n, double level, int from, int *at);

/* Raw C_R of one first-order solve (cr_only when lift_off is 0; with
   lift_off 1 a whole solve and its lift-off velocity, the quantity a
   finite element C_R compares with: docs/model.md, what a solve reports),
   or of one finite element solve at FC_FE_ELEMENTS per bay (model CI_MODEL_FE,
   cr_only).  *peak (may be NULL): the primary peak load.  Returns 0 or -1. */
int fc_cr(ci_model model, const ci_params *p, int lift_off, double *cr, double *peak);

/* The page: a body written first, then its document head once its height
   is known. */
typedef struct {
    double W;    /* width, px */
    double y;    /* the next free y, px */
    int n_areas; /* areas opened (their clip path ids) */
    strbuf body;
} fc_page;

/* A page W px wide with the title (in <g class="title">) at its top. */
void fc_page_start(fc_page *pg, double W, const char *title);

/* Places area a (its ranges and scales set by the caller) as the next
   one on the page: h px high across it, room for the y axis on the left;
   not drawn yet. */
void fc_page_place(fc_page *pg, double h, plot_area *a);

/* Opens <g class="plot"> with the area's clip path: what follows is drawn
   clipped to the area until fc_area_close(), which draws the frame and the
   axes with their titles and moves the page below them. */
void fc_area_open(fc_page *pg, const plot_area *a);
void fc_area_close(fc_page *pg, const plot_area *a, const char *x_title, const char *y_title);

/* A legend (plot_legend) and a caption (plot_caption) across the page,
   each below what is there. */
void fc_page_legend(fc_page *pg, const plot_key *k, int n);
void fc_page_caption(fc_page *pg, const char *const *lines, int n);

/* Writes the document (head sized to the content, the body, the end) to
   svg and releases the body.  Returns 0, or -1 when an allocation failed. */
int fc_page_finish(fc_page *pg, strbuf *svg, const char *title);

/* A polyline of x[], y[] in pieces by region: solid where C_R >= 0.98,
   dotted in the transition region, dashed in collapse (the paper's Fig. 14),
   in colour at width. */
void fc_line_by_region(strbuf *b, const plot_area *a, const double *x, const double *y,
                       const double *cr, int n, const char *colour);

#endif
