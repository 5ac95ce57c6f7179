/*
 * watchdog.h - the HTTP server's watchdog thread: what runs too long is
 * stopped, what arrives too slowly is closed.
 *
 *  - Budgets: every computing request holds a slot with its hd_budget
 *    (handler.h).  A computation past its deadline, or whose client has
 *    gone, gets its cancel flag set within WD_TICK_MS; the core then stops
 *    within CI_CANCEL_EVERY steps.
 *  - Read deadlines: every connection is registered while it is open.  One
 *    whose request (headers and body) has not arrived within read_s of the
 *    connection's start or of its previous answer is shut down (the HTTP
 *    library then sees the end of the stream and closes it).  An idle
 *    keep-alive connection therefore lasts read_s, and a client that
 *    trickles its headers cannot hold a connection longer than that.
 *
 * Thread-safe: slots and connections are taken and released from any
 * thread.  The watchdog owns nothing it watches: a connection's socket
 * belongs to the HTTP library, which must call wd_conn_close before it
 * closes the socket (libmicrohttpd's connection-closed notice comes first).
 */
#ifndef COLIMPACT_WATCHDOG_H
#define COLIMPACT_WATCHDOG_H

#include "handler.h"

#define WD_TICK_MS 10 /* the watchdog's period: a deadline is seen within it */

typedef struct watchdog watchdog;
typedef struct wd_slot wd_slot;
typedef struct wd_conn wd_conn;

/* A watchdog with n_slots budget slots, closing connections whose request
   takes longer than read_s seconds to arrive (0: never).  NULL when out of
   memory or the thread cannot start.  Stop it with wd_stop. */
watchdog *wd_start(int n_slots, double read_s);

/* Stops the thread and frees everything; every slot must be ended and every
   connection closed first (the HTTP library is stopped). */
void wd_stop(watchdog *w);

/* A free slot for a computation on the client socket fd (-1: unknown, no
   disconnect check), its deadline max_s seconds from now (0: none).  NULL
   when every slot is taken. */
wd_slot *wd_slot_begin(watchdog *w, int fd, double max_s);

/* The slot's budget, to bind (hd_budget_bind) in the thread that computes. */
hd_budget *wd_slot_budget(wd_slot *s);

/* The computation is over: the slot is free again.  A cancelled one is
   logged on stderr (why, after how long) with method, url and the answer's
   status.  s may be NULL. */
void wd_slot_end(wd_slot *s, const char *method, const char *url, int status);

/* Cancel every computation now (shutdown: the deadline of the wait). */
void wd_cancel_all(watchdog *w);

/* Register the connection on socket fd, its read clock started; NULL when
   out of memory (then it has no read deadline).  addr is its peer, for the
   log line when it is closed (may be NULL). */
wd_conn *wd_conn_open(watchdog *w, int fd, const char *addr);

/* Start (1) or stop (0) the connection's read clock: started when the
   server waits for a request, stopped while it computes and answers one.
   Restarting a running clock keeps its start.  c may be NULL. */
void wd_conn_reading(wd_conn *c, int reading);

/* The first bytes of a request have arrived on c (the request line): a
   connection closed at its read deadline after this is logged, an idle
   keep-alive one is not.  c may be NULL. */
void wd_conn_begun(wd_conn *c);

/* Unregister and free c (NULL: nothing), before its socket is closed. */
void wd_conn_close(watchdog *w, wd_conn *c);

/* Connections shut down so far with part of a request in (wd_conn_begun). */
long wd_read_timeouts(watchdog *w);

#endif
