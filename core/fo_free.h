/* fo_free.h - exact free flight of the first-order model (alpha = 0, undamped). */
#ifndef FO_FREE_H
#define FO_FREE_H

#include "core_int.h"

/* Fly from (*tau, *x) (just after a lift-off) to the next contact (returns 1,
 * *tau and *x at the re-contact) or to stop (returns 0), reporting the
 * events and samples on the way to rec; *steps counts the scan's steps.
 * The scan is a long loop too (a grazing orbit advances by 0.01 v a step):
 * it reads o->cancel every CI_CANCEL_EVERY steps and returns
 * FO_FLY_CANCELLED once it is set, FO_FLY_MAX_STEPS when *steps reaches
 * o->max_steps (*tau and *x at the last point scanned, events reported up
 * to it). */
#define FO_FLY_CANCELLED (-1)
#define FO_FLY_MAX_STEPS (-2)
int fo_free_fly(const fo_sys *sy, rec_state *rec, const ci_options *o, double *tau, fo_state *x,
                double stop, long *steps);

/* The error of a flight that returned FO_FLY_CANCELLED or FO_FLY_MAX_STEPS
   (back) at tau, in the solve named what. */
ci_status fo_fly_failed(ci_error *err, int back, const ci_options *o, double tau, const char *what,
                        long steps);

#endif
