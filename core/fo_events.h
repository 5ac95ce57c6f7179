/* fo_events.h - events inside one accepted step of the first-order model. */
#ifndef FO_EVENTS_H
#define FO_EVENTS_H

#include "ci_internal.h"

/* State at time tau inside the segment [ta, tb]. */
typedef void (*fo_eval_fn)(void *ctx, double tau, fo_state *x);

typedef struct {
    const fo_sys *sy;
    ci_rec *rec;
    fo_eval_fn eval;
    void *ctx;
    int contact;       /* phase of the whole segment */
    double ta, tb;
    fo_state xa, xb;
} fo_segment;

/* Locate the events of the segment in time order and report them, then the
 * history samples inside it, then the end point's load. */
void fo_segment_events(const fo_segment *sg);

/* Cubic Hermite interpolation of a stepper's step: positions from positions
 * and velocities, velocities from velocities and accelerations. */
typedef struct {
    double ta, h;
    fo_state xa, xb;
    double aua, afa, aub, afb; /* accelerations at both ends */
} fo_hermite;
void fo_hermite_eval(void *ctx, double tau, fo_state *x);

#endif
