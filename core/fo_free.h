/* fo_free.h - exact free flight of the first-order model (alpha = 0, undamped). */
#ifndef FO_FREE_H
#define FO_FREE_H

#include "ci_internal.h"

/* Fly from (*tau, *x) (just after a lift-off) to the next contact (returns 1,
 * *tau and *x at the re-contact) or to stop (returns 0), reporting the
 * events and samples on the way to rec; *steps counts the scan's steps. */
int fo_free_fly(const fo_sys *sy, ci_rec *rec, double *tau, fo_state *x, double stop, long *steps);

#endif
