/* chart_data.c - the speed-accuracy chart's data: read back from chart.csv,
 * and drawn as panels (chart_svg.h). */
#include "chart_data.h"

#include "chart_svg.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Copies the text of line between after and the first until (or the line's
   end, a final '.' and newline dropped) into dst. */
static void between(const char *line, const char *after, const char *until, char *dst, size_t n)
{
    const char *s = strstr(line, after);
    if (!s || n == 0)
        return;
    s += strlen(after);
    const char *e = until ? strstr(s, until) : NULL;
    size_t len = e ? (size_t)(e - s) : strcspn(s, "\n");
    if (!e && len > 0 && s[len - 1] == '.')
        len--;
    if (len >= n)
        len = n - 1;
    memcpy(dst, s, len);
    dst[len] = 0;
}

/* One header line ('#'): the facts the caption names. */
static void header_line(const char *line, chart_data *d)
{
    if (strstr(line, "Regenerate: ")) {
        between(line, "Regenerate: ", ". Machine: ", d->cmd, sizeof d->cmd);
        between(line, ". Machine: ", NULL, d->machine, sizeof d->machine);
    }
    const char *r = strstr(line, "# References: ");
    if (r) {
        const char *fe = strstr(r, "finite elements "), *own = strstr(r, "C_R median ");
        double med;
        if (fe)
            d->fe_ref = atoi(fe + strlen("finite elements "));
        const char *chk = strstr(r, "error |");
        if (chk)
            d->fe_check = atoi(chk + strlen("error |"));
        if (own)
            sscanf(own, "C_R median %lf worst %lf", &med, &d->chk_cr_max);
    }
}

/* One setting's row: method,"setting",n_ok,n_scenes,median_us,steps, then
   cr_err_fe median and worst, cr_err_fo median and worst, four peak
   errors, front_fe, front_fo. */
static int row(const char *line, chart_data *d)
{
    const char *q = strchr(line, '"'), *q2 = q ? strchr(q + 1, '"') : NULL;
    if (!q || !q2 || q == line || d->ns >= CHART_MAX_SET)
        return -1;
    int k = d->ns, n_ok, n, fe, fo;
    double us, steps, v[8];
    size_t ml = (size_t)(q - line - 1);
    if (ml >= sizeof d->method[k])
        ml = sizeof d->method[k] - 1;
    memcpy(d->method[k], line, ml);
    d->method[k][ml] = 0;
    if (sscanf(q2 + 1, ",%d,%d,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d,%d", &n_ok, &n, &us,
               &steps, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &fe, &fo) != 14)
        return -1;
    int all = n_ok == n;
    d->cost[k] = all ? us : NAN;
    d->efe[k] = all ? v[1] : NAN;
    d->efo[k] = all ? v[3] : NAN;
    d->on_fe[k] = fe;
    d->on_fo[k] = fo;
    d->n_scenes = n;
    d->ns++;
    return 0;
}

int chart_data_read(FILE *csv, chart_data *d)
{
    memset(d, 0, sizeof *d);
    char line[4096];
    int header = 0;
    while (fgets(line, sizeof line, csv)) {
        if (line[0] == '#')
            header_line(line, d);
        else if (strncmp(line, "method,", 7) == 0)
            header = 1;
        else if (header && line[0] != '\n' && row(line, d) != 0)
            return -1;
    }
    return header && d->ns > 0 ? 0 : -1;
}

/* The settings on a front (flag), in increasing cost. */
static int front_of(const chart_data *d, const int *flag, const double *err, double *fx, double *fy)
{
    int n = 0;
    for (int k = 0; k < d->ns; k++) {
        if (!flag[k])
            continue;
        int i = n++;
        for (; i > 0 && fx[i - 1] > d->cost[k]; i--) {
            fx[i] = fx[i - 1];
            fy[i] = fy[i - 1];
        }
        fx[i] = d->cost[k];
        fy[i] = err[k];
    }
    return n;
}

/* One series per method, in the order the methods first appear. */
static int series_of(const chart_data *d, double *xs, double *yfe, double *yfo,
                     chart_series *ser_fe, chart_series *ser_fo)
{
    int nser = 0, pos = 0;
    for (int k = 0; k < d->ns && nser < 8; k++) {
        int seen = 0;
        for (int j = 0; j < k; j++)
            seen |= strcmp(d->method[j], d->method[k]) == 0;
        if (seen)
            continue;
        int start = pos;
        for (int j = k; j < d->ns; j++)
            if (strcmp(d->method[j], d->method[k]) == 0) {
                xs[pos] = d->cost[j];
                yfe[pos] = d->efe[j];
                yfo[pos] = d->efo[j];
                pos++;
            }
        ser_fe[nser] = (chart_series){d->method[k], pos - start, xs + start, yfe + start};
        ser_fo[nser] = (chart_series){d->method[k], pos - start, xs + start, yfo + start};
        nser++;
    }
    return nser;
}

int chart_data_svg(const chart_data *d, FILE *out)
{
    double xs[CHART_MAX_SET], yfe[CHART_MAX_SET], yfo[CHART_MAX_SET];
    chart_series ser_fe[8], ser_fo[8];
    int nser = series_of(d, xs, yfe, yfo, ser_fe, ser_fo);
    double fx_fe[CHART_MAX_SET], fy_fe[CHART_MAX_SET], fx_fo[CHART_MAX_SET], fy_fo[CHART_MAX_SET];
    int nfe = front_of(d, d->on_fe, d->efe, fx_fe, fy_fe);
    int nfo = front_of(d, d->on_fo, d->efo, fx_fo, fy_fo);
    chart_panel pan[2] = {
        {"worst C_R error vs converged finite elements", "median time per solve, us",
         "worst |C_R error|", nser, ser_fe, nfe, fx_fe, fy_fe, 1e-13},
        {"worst C_R error vs converged first-order", "median time per solve, us",
         "worst |C_R error|", nser, ser_fo, nfo, fx_fo, fy_fo, 1e-13},
    };
    char cap[5][400];
    snprintf(cap[0], sizeof cap[0],
             "%d scenes (e = 0.01, N = 1, alpha_bar 0 and 0.05, eps_E 1e-4, 1e-3, 5e-3; 3 (m, v) "
             "per region), listed in docs/chart.csv.",
             d->n_scenes);
    snprintf(cap[1], sizeof cap[1],
             "Each marker is one setting (tolerance, fixed step, mesh); settings that failed on a "
             "scene are not drawn (n_ok in the CSV). Errors below 1e-13 drawn at 1e-13.");
    snprintf(cap[2], sizeof cap[2],
             "References: finite elements %d el/bay (own error vs %d: worst %.1e in C_R); "
             "first-order adaptive rtol 1e-12. First-order C_R vs FE is cr_liftoff.",
             d->fe_ref, d->fe_check, d->chk_cr_max);
    snprintf(cap[3], sizeof cap[3], "Regenerate: %s.", d->cmd);
    snprintf(cap[4], sizeof cap[4], "Machine: %s.", d->machine);
    const char *caps[5] = {cap[0], cap[1], cap[2], cap[3], cap[4]};
    return chart_svg_write(out, "colimpact: speed against accuracy", pan, 2, caps, 5);
}
