/*
 * fuzz.h - what the libFuzzer harnesses of fuzz/ share (see the README's
 * "Fuzzing" paragraph and `make fuzz`).
 *
 * Every harness feeds the bytes libFuzzer gives it, as they are (not
 * NUL-terminated: an over-read is AddressSanitizer's to see), to one
 * handler, frees everything it got back (LeakSanitizer is on) and checks
 * what the handler promises: a reply always has a body, a status among
 * those the contract names.  A broken promise aborts (a crash to
 * libFuzzer).
 *
 * Each handler call runs under the service's own work budget
 * (fuzz_budget_begin: an hd_budget bound as the HTTP server binds one, a
 * watchdog thread setting its cancel flag past the deadline): a request
 * estimated over the budget is refused (422 limit_exceeded) before any
 * work, one that runs past its deadline stops (503 deadline_exceeded).
 * The budget is in seconds of the optimised build (the estimate's); the
 * deadline is stretched FUZZ_SLOWDOWN times for the sanitizers.  The guard
 * (fuzz_guard.c) keeps only what the budget cannot see, the size of the
 * answer; build with -DFUZZ_NO_GUARD (make fuzz FUZZ_GUARD=0) to fuzz
 * without it.
 */
#ifndef COLIMPACT_FUZZ_H
#define COLIMPACT_FUZZ_H

#include <stddef.h>
#include <stdint.h>

#include "handler.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The budget of one handler call: max_seconds of the estimate (the
   optimised build's), its deadline FUZZ_SLOWDOWN times that in real time.
   Per target, so that the longest admitted input stays well under its
   -timeout under the sanitizers (a solve input runs twice). */
#define FUZZ_SLOWDOWN        10.0 /* ASan + UBSan at -O1 against -O2, measured 3-10 x */
#define FUZZ_BUDGET_SOLVE_S  0.2  /* s: x 2 calls x FUZZ_SLOWDOWN = 4 s of the 10 s -timeout */
#define FUZZ_BUDGET_BATCH_S  0.2  /* the items share it; the stream the same again */
#define FUZZ_BUDGET_SWEEP_S  0.4
#define FUZZ_BUDGET_REGION_S 0.8 /* the default map (61 x 25) is estimated at ~0.3 s */

/* Binds the budget to the calling thread and starts its deadline. */
void fuzz_budget_begin(double max_seconds);
/* Unbinds it (the watchdog leaves it alone). */
void fuzz_budget_end(void);

/* What a request is for the guard. */
typedef enum { FG_SOLVE, FG_BATCH, FG_SWEEP, FG_REGIONS } fg_kind;

/* 1 when the request text data[0..size) asks for an answer the harness can
   afford to write, 0 when not (always 1 with FUZZ_NO_GUARD).  Not JSON, or
   not an object: 1 (the parser's answer is cheap). */
int fuzz_affordable(const uint8_t *data, size_t size, fg_kind kind);

/* Aborts with a message unless the reply keeps the handler's promises:
   a body (JSON unless content_type says otherwise), a status in
   {200, 400, 413, 422, 500, 503} (503: stopped at the deadline). */
void fuzz_check_reply(const char *what, const hd_reply *r);

/* Aborts with the message (a harness's own check failed). */
#if defined(__GNUC__)
__attribute__((noreturn, format(printf, 1, 2)))
#endif
void fuzz_fail(const char *fmt, ...);

/* Once per process: gsl_set_error_handler_off(). */
void fuzz_init_once(void);

#endif
