/* chart_svg.h - a small SVG writer for the speed-accuracy chart: panels of
 * log-log scatter series (error against time), a legend and a staircase
 * Pareto front per panel, and caption lines under the plot. */
#ifndef CHART_SVG_H
#define CHART_SVG_H

#include <stdio.h>

typedef struct {
    const char *name; /* legend text */
    int n;
    const double *x, *y; /* n points (time, error), linear values; NaN = skip */
} chart_series;

typedef struct {
    const char *title, *xlabel, *ylabel;
    int n_series;
    const chart_series *series;
    int n_front;
    const double *front_x, *front_y; /* the front in increasing x */
    double y_floor;                  /* errors below are drawn at this value */
} chart_panel;

/* Write the panels side by side as one standalone SVG document to out, the
 * caption lines (plain text, escaped here) below them.  Returns 0, or -1 if
 * the stream reported an error. */
int chart_svg_write(FILE *out, const char *title, const chart_panel *panels, int n_panels,
                    const char *const *caption, int n_caption);

#endif
