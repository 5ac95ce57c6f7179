/*
 * note.h - what a handler did for the request it answered, told to the
 * transport that asked: the solves it computed, by model, and its cache
 * lookups.  The HTTP server binds a note to the thread that handles a
 * request (as it binds the work budget, budget.h) and reads it when the
 * answer goes out, for its log line and its metrics; without a bound note
 * (the command line) every call here does nothing.
 *
 * Thread-safe: the note is the calling thread's own.
 */
#ifndef COLIMPACT_NOTE_H
#define COLIMPACT_NOTE_H

#include "colimpact/colimpact.h"

#include <stddef.h>

/* The models a solve is answered by (auto always picks one of them). */
enum { HD_NOTE_MODELS = 3 };

typedef struct {
    long long solves[HD_NOTE_MODELS]; /* by model: ci_model - CI_MODEL_LINEAR */
    long long cache_hits;             /* answers found in the cache */
    long long cache_misses;           /* answers computed and offered to the cache */
    int has_answer;                   /* answer_hash is set (hd_note_answer) */
    unsigned long long answer_hash;   /* of the answer as stored: its entity tag (http_nice.h) */
} hd_note;

/* Bind n (NULL: none) to the calling thread; the caller owns it and keeps
   it alive while bound.  Notes add up: a request run twice (deferred to
   the long lane) keeps what its first run did. */
void hd_note_bind(hd_note *n);

/* count solves computed by model m (CI_MODEL_AUTO is not counted). */
void hd_note_solves(ci_model m, long long count);

/* One answer found in the cache. */
void hd_note_cache_hit(void);

/* One answer computed and offered to the cache (stored, queued or
   dropped): a miss.  A lookup that finds nothing and is then refused (over
   the budget, deferred) is no miss. */
void hd_note_cache_miss(void);

/* The answer as it is (or would be) stored in the cache, len bytes: its
   hash becomes the answer's entity tag (the last one noted wins).  A hit
   notes the stored body before it is marked "cached": true, so the first
   answer and its repeats share the tag, across restarts too. */
void hd_note_answer(const char *body, size_t len);

/* The model of the solves n counts: its name when they are all of one
   model, "mixed" when of several, "-" when there were none. */
const char *hd_note_model(const hd_note *n);

#endif
