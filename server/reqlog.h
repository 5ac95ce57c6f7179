/*
 * reqlog.h - the request log: one line per answer on stderr, as text or
 * as one JSON object, and the request ids the lines and the answers'
 * X-Request-Id carry.
 *
 * Text (fields separated by one space; a request target's bytes outside
 * printable ASCII, spaces and backslashes written \xHH):
 *
 *   TIME CLIENT METHOD TARGET STATUS BYTES DURATIONms CACHE MODEL ID
 *
 * for instance "2026-12-22T11:33:17.123Z 127.0.0.1 POST /v1/solve 200 1536
 * 0.812ms miss first_order 5f3a9c0e12ab34cd" (one line).  JSON: one object
 * a line, {"time", "client", "method", "path", "status", "bytes",
 * "duration_ms", "cache", "model", "request_id"}, cache and model null
 * where the text says "-", a target's bytes outside printable ASCII
 * written \u00HH.
 *
 * Each line is formatted whole and written with one write(2): the lines
 * of two threads do not mix (on a pipe, while a line is within PIPE_BUF).
 * Thread-safe; the id source is the server's, explicit (no global state).
 */
#ifndef COLIMPACT_REQLOG_H
#define COLIMPACT_REQLOG_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

enum {
    RL_ID_MAX = 128,      /* the longest X-Request-Id kept */
    RL_TARGET_MAX = 4096, /* request target bytes logged; longer ones end in "..." */
    RL_ADDR_MAX = 64      /* room for a client address */
};

typedef enum { RL_TEXT = 0, RL_JSON } rl_format;

/* Where made request ids come from: a counter mixed with the start time,
   so that every id made by one process differs. */
typedef struct {
    uint64_t seed;
    atomic_ullong next;
} rl_ids;

void rl_ids_init(rl_ids *ids, uint64_t seed);

/* The id of a request: given (an X-Request-Id value, NULL: none) when it
   is 1 to RL_ID_MAX printable ASCII characters without spaces, else a new
   one of 16 hex digits.  out has room for RL_ID_MAX + 1 bytes. */
void rl_request_id(rl_ids *ids, const char *given, char *out);

/* 1 when s is a request id kept as given. */
int rl_id_valid(const char *s);

/* One answered request. */
typedef struct {
    double time_s;      /* the answer's time of day, seconds since the epoch */
    const char *client; /* address ("" or NULL: "-") */
    const char *method;
    const char *target; /* path with query, as the client sent it */
    int status;
    long long bytes;   /* the body's bytes sent */
    double ms;         /* from arrival to answer */
    const char *cache; /* "hit", "miss", "miss(write-failed)", or NULL */
    const char *model; /* the model that solved, or NULL / "-" */
    const char *id;
} rl_entry;

/* The line of e in format f, newline included (malloc'd; NULL when out
   of memory). */
char *rl_format_line(const rl_entry *e, rl_format f);

/* RFC 3339 UTC with milliseconds, "2026-12-22T11:33:17.123Z", into out
   (at least 25 bytes). */
void rl_time(double time_s, char *out, size_t n);

/* Format e and write it to fd in one write. */
void rl_write(int fd, const rl_entry *e, rl_format f);

#endif
