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
 * The guard (fuzz_guard.c) keeps each input's work bounded until the
 * service's own work budget lands: it refuses requests that ask for work
 * known to take longer than the target's -timeout (see fuzz_guard.c for
 * the bounds and why).  Build with -DFUZZ_NO_GUARD (make fuzz
 * FUZZ_GUARD=0) to fuzz without it: then those inputs are reported by
 * -timeout, which is what the budget must fix.
 */
#ifndef COLIMPACT_FUZZ_H
#define COLIMPACT_FUZZ_H

#include <stddef.h>
#include <stdint.h>

#include "handler.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* What a request is for the guard. */
typedef enum { FG_SOLVE, FG_BATCH, FG_SWEEP, FG_REGIONS } fg_kind;

/* 1 when the request text data[0..size) may be run within the budget, 0
   when it asks for known-slow work (always 1 with FUZZ_NO_GUARD).  Not
   JSON, or not an object: 1 (the parser's answer is cheap). */
int fuzz_affordable(const uint8_t *data, size_t size, fg_kind kind);

/* Aborts with a message unless the reply keeps the handler's promises:
   a body (JSON unless content_type says otherwise), a status in
   {200, 400, 413, 422, 500}. */
void fuzz_check_reply(const char *what, const hd_reply *r);

/* Aborts with the message (a harness's own check failed). */
#if defined(__GNUC__)
__attribute__((noreturn, format(printf, 1, 2)))
#endif
void fuzz_fail(const char *fmt, ...);

/* Once per process: gsl_set_error_handler_off(). */
void fuzz_init_once(void);

#endif
