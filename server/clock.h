/*
 * clock.h - the server's one clock: CLOCK_MONOTONIC, for durations and
 * deadlines (never the time of day).
 */
#ifndef COLIMPACT_CLOCK_H
#define COLIMPACT_CLOCK_H

/* Milliseconds since an arbitrary start (monotonic). */
double clock_ms(void);

/* Microseconds since the same start. */
long long clock_us(void);

#endif
