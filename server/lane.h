/*
 * lane.h - a bounded pool of worker threads for long work: the HTTP
 * server's long lane.
 *
 * Requests estimated to take long (region maps, large sweeps and batches,
 * finite elements above a cost) run here, so that no thread of the HTTP
 * library is held by them and short requests (health, cache hits, small
 * solves) are answered at once.  The lane holds at most `threads` running
 * and `queue` waiting jobs; a place is reserved before the job exists, so a
 * transport can refuse (503) before it commits to anything.  The workers
 * run at a lower scheduling priority (nice), which the threads they start
 * inherit: on a loaded machine the short lane gets the cores first.
 *
 * Thread-safe.  The lane does not own its jobs' arguments.
 */
#ifndef COLIMPACT_LANE_H
#define COLIMPACT_LANE_H

#define LANE_NICE 19 /* added to the workers' nice value (19: the lowest priority) */

typedef struct lane lane;

/* A lane of `threads` workers (>= 1) and `queue` waiting places (>= 0),
   the workers niced by nice_incr.  NULL when out of memory or a thread
   cannot start. */
lane *lane_start(int threads, int queue, int nice_incr);

/* Reserve a place for one job: 0, or -1 when threads + queue places are
   taken (then answer 503 at once).  lane_release gives it back: a job
   calls it when its work is done, before it hands its result on, so that
   the client's next request finds the place free; a reservation that is
   not used is given back the same way. */
int lane_reserve(lane *l);
void lane_release(lane *l);

/* Run fn(arg) on a worker, in a reserved place (never fails); fn calls
   lane_release(l) once. */
void lane_submit(lane *l, void (*fn)(void *), void *arg);

/* Jobs waiting, and running now (for logs and metrics): running counts a
   job from the end of its wait to its lane_release (so a job whose answer
   is out no longer counts), and a place reserved but not yet submitted. */
int lane_waiting(lane *l);
int lane_running(lane *l);

/* Lower the calling thread's priority by incr (> 0; per thread on Linux;
   the threads it starts, a region map's solvers, inherit it). */
void lane_nice_self(int incr);

/* Run what is queued, then join the workers and free the lane. */
void lane_stop(lane *l);

#endif
