/*
 * budget.h - the work budget of a request, and the replies for what the
 * core refused or stopped (worded with that budget).
 */
#ifndef COLIMPACT_BUDGET_H
#define COLIMPACT_BUDGET_H

#include <stdatomic.h>

#include "colimpact/colimpact.h"
#include "reply.h"

/* Fill *out with the reply for a failed core call: CI_EINVAL -> 400
   "invalid_request", CI_EUNSTABLE -> 422 "unstable_step", CI_ELIMIT -> 422
   "limit_exceeded", CI_EMODEL -> 422 "model_error", CI_ENOTIMPL -> 422
   "not_implemented", CI_ENOMEM -> 500 "out_of_memory", CI_ECANCELLED -> 503
   "deadline_exceeded" (field options.max_seconds; the message names the
   limit that applied); the field and message are the core's. */
void hd_reply_core_error(hd_reply *out, ci_status status, const ci_error *err);

/* A core error that names a field the request spells otherwise (a map's
   m_range for the params.m of its corner): when err names from, it names
   field instead, and a message that starts with from starts with shown. */
void hd_core_error_rename(ci_error *err, const char *from, const char *field, const char *shown);

/* The parts of that reply, for an error object inside a larger answer (a
   sweep point): the same HTTP status, code, field ("" for null) and
   message. */
typedef struct {
    int http;
    const char *code; /* static */
    char field[65];   /* ci_error's 64 bytes and a NUL */
    char message[1024];
} hd_core_error;
void hd_core_error_of(ci_status status, const ci_error *err, hd_core_error *out);

/*
 * A transport with a deadline (the HTTP server) binds an hd_budget to the
 * thread that handles a request; every handler then estimates the work
 * before doing any (ci_estimate_work and its sweep / regions forms) and
 * refuses what exceeds the limit with 422 "limit_exceeded" (field: what
 * drives the product), and hands the core the cancel flag: a computation
 * past the deadline, or whose client went away, stops and answers 503
 * "deadline_exceeded".  The limit is options.max_seconds when the request
 * gives one, at most max_seconds of the budget.  Without a bound budget
 * (the command line) only options.max_seconds applies, and only to the
 * estimate: no deadline. */
typedef struct {
    double max_seconds;       /* the server's limit per request, 0 = none */
    atomic_int cancel;        /* set by the transport: 1 deadline, 2 client gone */
    atomic_llong deadline_us; /* CLOCK_MONOTONIC microseconds; the handler may bring it
                                 forward (options.max_seconds); 0 = none */
    long long start_us;       /* when the computation started */
    double limit_s;           /* the limit that applied (for the messages) */
    double estimated;         /* estimated seconds admitted so far (a batch's items add up) */
    double defer_above_s;     /* > 0: work estimated above it is not done here (deferred) */
    int deferred;             /* set by hd_budget_admit: the request must run elsewhere */
} hd_budget;

/* Bind b (NULL: none) to the calling thread for the requests it handles
   next.  The caller owns b and keeps it alive while bound. */
void hd_budget_bind(hd_budget *b);

/* Admit work w for options opt under the bound budget (or opt->max_seconds
   alone): 0 with opt->cancel set to the budget's flag, or -1 with out the
   422 limit_exceeded reply.  Work within the limits but estimated (with
   what the request admitted before) above the budget's defer_above_s is
   not admitted either: -1, the budget marked deferred and out a 503 that
   the transport does not send; it runs the request again where long work
   may run (the HTTP server's long lane), with defer_above_s 0. */
int hd_budget_admit(ci_options *opt, const ci_work *w, hd_reply *out);

/*
 * Progress: a caller that shows how far a long computation is (a job's
 * state, the command line's progress bar) binds an hd_progress to the
 * thread; every admitted piece of work then adds its expected solves
 * (ci_work.solves) and counts its model runs in the meter, read from any
 * thread.  Independent of the budget: binding one changes no answer.
 */
typedef struct {
    ci_meter meter;               /* the runs done (meter.runs), from any thread */
    atomic_llong solves_expected; /* the admitted work's ci_work.solves, summed */
} hd_progress;

/* Bind p (NULL: none) to the calling thread; the caller owns p, zeroed
   with hd_progress_reset, and keeps it alive while bound. */
void hd_progress_bind(hd_progress *p);
void hd_progress_reset(hd_progress *p);

/* 1 when the bound budget has deferred the request (a batch stops at
   once: its items run again elsewhere). */
int hd_budget_deferred(void);

#endif
