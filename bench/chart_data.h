/* chart_data.h - what the speed-accuracy chart shows: one row per setting
 * (its method, median cost and worst C_R errors, whether it is on each
 * front) and the caption's facts.  build/chart fills it from its runs;
 * chart_data_read takes it back from the chart.csv a run wrote, so that
 * the picture can be drawn again without the minutes of timing
 * (build/chart --svg-from). */
#ifndef CHART_DATA_H
#define CHART_DATA_H

#include <stdio.h>

#define CHART_MAX_SET 96

typedef struct {
    int ns; /* settings */
    char method[CHART_MAX_SET][16];
    double cost[CHART_MAX_SET];     /* median us per solve; NaN: failed on some scene */
    double efe[CHART_MAX_SET];      /* worst C_R error vs FE; NaN likewise */
    double efo[CHART_MAX_SET];      /* worst C_R error vs FO; NaN likewise */
    int on_fe[CHART_MAX_SET];       /* on the front against FE */
    int on_fo[CHART_MAX_SET];       /* on the front against FO */
    int n_scenes, fe_ref, fe_check; /* scenes; FE reference and check meshes, el/bay */
    double chk_cr_max;              /* the FE reference's own worst C_R error */
    char machine[256], cmd[300];
} chart_data;

/* d from the text of a chart.csv: 0, or -1 when it is not one. */
int chart_data_read(FILE *csv, chart_data *d);

/* The chart of d as an SVG document to out: 0, or -1 on a write error. */
int chart_data_svg(const chart_data *d, FILE *out);

#endif
