/* bench_batch.c - solve time without process start-up: the 24 scenes of
 * bench_solve (e = 0.01, N = 1; m in {1, 4.5, 10, 30}, v in {0.3, 1, 3},
 * alpha in {0, 0.05}; first_order, default options) as JSON requests run
 * in-process through hd_batch_item and hd_batch_stream, the code of
 * `colimpact batch`.  Per scene the minimum over the repetitions of
 *   core: cost.compute_ms of the answer (ci_solve alone),
 *   line: hd_batch_item wall time (JSON parse + solve + JSON print),
 * then the median and maximum over the answered scenes; the whole stream
 * (24 lines in, 24 lines out) per line; the worst |cr_raw - cr_raw of the
 * same request with "integrator":"adaptive","tolerance":1e-12|.  A refused
 * scene (a 422) is counted, not timed.  Rows: history 0 (one pass to the
 * proven separation) and the default history (400 samples: two passes).
 * Targets: core median under 10 us; line median at most 12 us
 * without history and 150 us with the default history.
 * `make bench`, or build/bench_batch alone. */
#include "batch.h"

#include "bench_util.h"

#include <cjson/cJSON.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NSC  24
#define REPS 60

typedef struct {
    double m, v, alpha;
} scene;

/* The request of a scene: history < 0 leaves the default, ref asks for the
   adaptive reference. */
static void request_text(char *out, size_t size, const scene *s, int history, int ref)
{
    char opt[160] = "";
    if (history >= 0 || ref)
        snprintf(opt, sizeof opt, ",\"options\":{%s%s%s}",
                 history >= 0 ? (history == 0 ? "\"history\":0" : "\"history\":400") : "",
                 history >= 0 && ref ? "," : "",
                 ref ? "\"integrator\":\"adaptive\",\"tolerance\":1e-12" : "");
    snprintf(out, size,
             "{\"model\":\"first_order\",\"params\":{\"m\":%g,\"v\":%g,\"e\":0.01,\"alpha\":%g,"
             "\"N\":1}%s}",
             s->m, s->v, s->alpha, opt);
}

/* A number at a dotted path of an answer body (NAN if absent). */
static double field(const char *body, const char *obj, const char *key)
{
    cJSON *o = cJSON_Parse(body);
    const cJSON *x = o;
    double v = NAN;
    if (x && obj)
        x = cJSON_GetObjectItemCaseSensitive(x, obj);
    x = x ? cJSON_GetObjectItemCaseSensitive(x, key) : NULL;
    if (cJSON_IsNumber(x))
        v = x->valuedouble;
    cJSON_Delete(o);
    return v;
}

typedef struct {
    int answered, refused;
    double core_med, core_max, line_med, line_max, stream_per_line, worst;
} row;

static int run_row(const scene *sc, int history, row *out)
{
    static char req[NSC][256], refreq[256];
    double core[NSC], line[NSC], ref[NSC], cr[NSC];
    int ok[NSC];

    memset(out, 0, sizeof *out);
    for (int i = 0; i < NSC; i++) {
        hd_reply r;
        request_text(req[i], sizeof req[i], &sc[i], history, 0);
        request_text(refreq, sizeof refreq, &sc[i], 0, 1);
        hd_batch_item(refreq, strlen(refreq), NULL, 0, &r, NULL);
        ref[i] = r.http_status == 200 ? field(r.body, NULL, "cr_raw") : NAN;
        free(r.body);
        core[i] = line[i] = INFINITY;
        ok[i] = 1;
    }
    /* Repetitions outside, scenes inside: slow spells of the machine are
       spread over every scene instead of spoiling one. */
    for (int k = 0; k < REPS; k++)
        for (int i = 0; i < NSC; i++) {
            hd_reply r;
            double t0 = now_s();
            hd_batch_item(req[i], strlen(req[i]), NULL, 0, &r, NULL);
            double t = 1e6 * (now_s() - t0);
            if (r.http_status != 200) {
                if (k == 0 && history == 0)
                    printf("  refused (%d): m=%g v=%g alpha=%g: %.160s\n", r.http_status, sc[i].m,
                           sc[i].v, sc[i].alpha, r.body ? r.body : "");
                ok[i] = 0;
            } else {
                double c = 1e3 * field(r.body, "cost", "compute_ms");
                core[i] = fmin(core[i], c);
                line[i] = fmin(line[i], t);
                if (k == 0)
                    cr[i] = field(r.body, NULL, "cr_raw");
            }
            free(r.body);
        }
    double cs[NSC], ls[NSC];
    int n = 0;
    for (int i = 0; i < NSC; i++) {
        if (!ok[i]) {
            out->refused++;
            continue;
        }
        cs[n] = core[i];
        ls[n] = line[i];
        n++;
        double err = fabs(cr[i] - ref[i]);
        if (!(err <= out->worst)) /* a NaN (no reference) shows as NaN */
            out->worst = err;
    }
    out->answered = n;
    if (n == 0)
        return -1;
    out->core_med = median_of(cs, n);
    out->core_max = cs[n - 1];
    out->line_med = median_of(ls, n);
    out->line_max = ls[n - 1];

    /* The whole stream, as `colimpact batch` runs it. */
    char in[NSC * 260];
    size_t at = 0;
    for (int i = 0; i < NSC; i++)
        at += (size_t)snprintf(in + at, sizeof in - at, "%s\n", req[i]);
    double best = INFINITY;
    for (int k = 0; k < REPS / 10; k++) {
        FILE *fi = fmemopen(in, at, "r");
        char *obuf = NULL;
        size_t olen = 0;
        FILE *fo = open_memstream(&obuf, &olen);
        if (!fi || !fo) {
            fprintf(stderr, "fmemopen/open_memstream failed\n");
            return -1;
        }
        double t0 = now_s();
        int rc = hd_batch_stream(fi, fo, HD_BATCH_MAX_LINES);
        double t = 1e6 * (now_s() - t0) / NSC;
        fclose(fi);
        fclose(fo);
        int lines = 0;
        for (size_t j = 0; j < olen; j++)
            lines += obuf[j] == '\n';
        free(obuf);
        if (lines != NSC || rc != (out->refused ? 1 : 0)) {
            fprintf(stderr, "stream: %d lines, exit code %d\n", lines, rc);
            return -1;
        }
        best = fmin(best, t);
    }
    out->stream_per_line = best;
    return 0;
}

static const char *default_integrator(void)
{
    ci_options o;
    ci_options_default(&o);
    return ci_integrator_name(o.integrator);
}

int main(void)
{
    gsl_set_error_handler_off();
    const double ms[] = {1, 4.5, 10, 30}, vs[] = {0.3, 1, 3}, as[] = {0, 0.05};
    scene sc[NSC];
    int n = 0;
    for (int ia = 0; ia < 2; ia++)
        for (int iv = 0; iv < 3; iv++)
            for (int im = 0; im < 4; im++)
                sc[n++] = (scene){ms[im], vs[iv], as[ia]};

    printf("%d scenes (e = 0.01, N = 1; m in {1, 4.5, 10, 30}, v in {0.3, 1, 3}, alpha in "
           "{0, 0.05}),\nfirst_order, default integrator (%s), in-process through "
           "hd_batch_item / hd_batch_stream\n(the code of `colimpact batch`), minimum of %d "
           "repetitions per scene (stream: of %d)\n\n",
           NSC, default_integrator(), REPS, REPS / 10);
    row rows[2];
    const int hist[2] = {0, -1};
    for (int k = 0; k < 2; k++)
        if (run_row(sc, hist[k], &rows[k]) != 0)
            return 1;
    printf("\n%-16s %5s %7s %11s %9s %11s %9s %13s %12s\n", "history", "ok", "refused",
           "core_med_us", "core_max", "line_med_us", "line_max", "stream_mean", "worst_CRerr");
    for (int k = 0; k < 2; k++) {
        const row *r = &rows[k];
        printf("%-16s %5d %7d %11.2f %9.2f %11.2f %9.2f %13.2f %12.2e\n",
               k == 0 ? "0 (one pass)" : "400 (two-pass)", r->answered, r->refused, r->core_med,
               r->core_max, r->line_med, r->line_max, r->stream_per_line, r->worst);
    }
    printf("\ncore = cost.compute_ms (ci_solve alone); line = parse + solve + print of one "
           "request (median, max over the scenes);\nstream_mean = hd_batch_stream time / 24 lines "
           "(mean over the scenes); CRerr = |cr_raw - cr_raw(adaptive, tolerance 1e-12)|\n");
    int met = rows[0].core_med < 10.0 && rows[0].worst < 1e-4;
    printf("\ntarget: median under 10 us at C_R error under 1e-4: %s (history 0: "
           "median %.2f us, worst C_R error %.2e)\n",
           met ? "met" : "NOT met", rows[0].core_med, rows[0].worst);
    /* The whole line (parse + solve + print), median over the scenes. */
    const double line_target[2] = {12.0, 150.0};
    for (int k = 0; k < 2; k++) {
        double med = rows[k].line_med, lim = line_target[k];
        char verdict[96];
        if (med <= lim)
            snprintf(verdict, sizeof verdict, "met");
        else
            snprintf(verdict, sizeof verdict, "MISSED (by %.2f us, %.1fx the target)", med - lim,
                     med / lim);
        printf("target: line median at most %g us %s: %s (median %.2f us)\n", lim,
               k == 0 ? "without history" : "with the default history (400 samples)", verdict, med);
    }
    return 0;
}
