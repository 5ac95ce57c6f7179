/*
 * svg_sweep.h - a sweep answer as a picture (svg_sweep.c): C_R (raw) and
 * the primary peak load against the swept parameter, drawn with plot.h.
 */
#ifndef COLIMPACT_SVG_SWEEP_H
#define COLIMPACT_SVG_SWEEP_H

#include "colimpact/colimpact.h"
#include "colimpact/sweep.h"

/* What the picture is of: the computed sweep as its answer says it. */
typedef struct {
    ci_model model;            /* the model asked for (auto: chosen point by point) */
    ci_vary vary;              /* m (mass) or v (v0) */
    const ci_params *base;     /* the fixed parameters (its m or v is the first point's) */
    const ci_sweep_point *pts; /* the n points, in the request's order */
    int n;                     /* >= 1 */
    const double *si;          /* SI input: the varied quantity per point (kg, m/s), else NULL */
    const ci_physical *phys;   /* SI input: the column (the varied quantity unused), else NULL */
    double load_N;             /* SI input: newtons per unit of P_E */
    int log_spaced;            /* the values were asked for (or are) log-spaced */
} svg_sweep_in;

/* Two panels over the swept axis (log when the values span more than a
   decade or are log-spaced): C_R raw with the levels 0.98 and 0 faint, and
   the primary peak load with the linear prediction dashed beside another
   model's; the points' regions shaded along the axis (linear #cfe8cf,
   transition #fbe3b4, collapse #f4c7c3), a point without an answer a gap;
   with model auto a marker per point says which model answered.  Groups:
   title, plot (one per panel), legend, caption (the model, the fixed
   parameters; SI axes and the column's SI parameters for SI input).  A
   malloc'd SVG document, or NULL when out of memory. */
char *svg_sweep(const svg_sweep_in *in);

#endif
