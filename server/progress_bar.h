/*
 * progress_bar.h - the command line's progress bar: while a long map,
 * sweep or batch runs, a line on stderr redrawn in place (only when stderr
 * is a terminal), from the progress the handlers report (budget.h).
 */
#ifndef COLIMPACT_PROGRESS_BAR_H
#define COLIMPACT_PROGRESS_BAR_H

#include "budget.h"

#define PB_FIRST_MS 500 /* nothing is drawn for work done sooner */
#define PB_EVERY_MS 200 /* then a redraw this often */

typedef struct progress_bar progress_bar;

/* Draw p (owned by the caller, alive until pb_stop) on fd as "what": NULL,
   and nothing drawn, when fd is not a terminal or a thread cannot start.
   total > 0: the solves expected when the handlers cannot know them ahead
   (a batch's lines). */
progress_bar *pb_start(hd_progress *p, int fd, const char *what, long total);

/* Stop drawing and clear the line (NULL: nothing). */
void pb_stop(progress_bar *b);

/* The bar's text for done of expected solves after elapsed seconds, into
   out (at most cap bytes, cut to width columns); the drawing and the tests
   share it. */
void pb_format(const char *what, long done, long expected, double elapsed, int width, char *out,
               size_t cap);

#endif
