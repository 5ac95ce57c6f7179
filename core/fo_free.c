/* fo_free.c - exact free flight of the first-order model for alpha = 0 without
 * damping (shared by the fixed-step integrators). */
#include "fo_free.h"
#include "fo_events.h"
#include "roots.h"

#include <math.h>

/* Free flight for alpha = 0 without damping is known exactly:
 * u0 = u0s + V t, f = e + A cos(t/v) + B sin(t/v). */
typedef struct {
    const fo_sys *sy;
    double t0, u0, V, A, B, w;
} ff_exact;

static void ff_eval(void *ctx, double tau, fo_state *x)
{
    const ff_exact *ff = ctx;
    double t = tau - ff->t0, c = cos(ff->w * t), sn = sin(ff->w * t);
    x->u0 = ff->u0 + ff->V * t;
    x->du0 = ff->V;
    x->f = ff->sy->e + ff->A * c + ff->B * sn;
    x->df = ff->w * (ff->B * c - ff->A * sn);
}

static double ff_g(double tau, void *ctx) /* > 0 once the end is back at the wall */
{
    const ff_exact *ff = ctx;
    fo_state x;
    ff_eval((void *)ctx, tau, &x);
    return -fo_uR(ff->sy, x.u0, x.f);
}

ci_status fo_fly_failed(ci_error *err, int back, const ci_options *o, double tau, const char *what,
                        long steps)
{
    if (back == FO_FLY_CANCELLED)
        return err_cancelled(err, what, steps);
    return err_fail(err, CI_ELIMIT, "options.max_steps",
                    "the solve needs more than max_steps = %ld steps (stopped at tau = %.6g in a "
                    "free flight)",
                    o->max_steps, tau);
}

/* The scan advances by uR/D, where D bounds |uR'|, so no contact longer
 * than 0.01 v is stepped over. */
int fo_free_fly(const fo_sys *sy, rec_state *rec, const ci_options *o, double *tau, fo_state *x,
                double stop, long *steps)
{
    ff_exact ff = {sy, *tau, x->u0, x->du0, x->f - sy->e, x->df * sy->v, 1.0 / sy->v};
    double R = hypot(ff.A, ff.B);
    double D = fabs(ff.V) + 0.5 * (fabs(sy->e) + R) * R * ff.w;
    double dmin = 0.01 * sy->v, t = *tau, g = ff_g(t, &ff), te = stop;
    int back = 0, countdown = 1;
    while (t < stop) {
        if (core_cancel_tick(o, &countdown, CI_CANCEL_EVERY) || *steps >= o->max_steps) {
            back = core_cancelled(o) ? FO_FLY_CANCELLED : FO_FLY_MAX_STEPS;
            te = t;
            break;
        }
        double tn = t + fmax(dmin, -g / D);
        if (tn > stop)
            tn = stop;
        double gn = ff_g(tn, &ff);
        (*steps)++;
        if (gn > 0.0) {
            te = roots_find(ff_g, &ff, t, tn, fmin(g, -1e-300), gn, 1e-15 * (1.0 + tn));
            back = 1;
            break;
        }
        t = tn;
        g = gn;
    }
    fo_state xa = *x;
    ff_eval(&ff, te, x);
    fo_segment sg = {sy, rec, ff_eval, &ff, 0, *tau, te, xa, *x};
    fo_segment_events(&sg);
    *tau = te;
    return back;
}
