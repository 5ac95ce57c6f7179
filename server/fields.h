/*
 * fields.h - strict readers of request members, shared by the request
 * parsers (solve, sweep, regions).  Each reports a failure as a 400 reply
 * naming the field (a dotted path) and returns -1; getters return 1 when the
 * member is present, 0 when absent.
 */
#ifndef COLIMPACT_FIELDS_H
#define COLIMPACT_FIELDS_H

#include "reply.h"

#include <cjson/cJSON.h>

#define FIELD_LEN 160 /* a dotted field path */
#define KEY_SHOWN 64  /* bytes of an unknown key echoed back */

/* Fill err with a 400 (code, field, printf-style message); returns -1. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
int fd_bad(hd_reply *err, const char *code, const char *field, const char *fmt, ...);
/* out (FIELD_LEN bytes) = path.key, or key at the top level (path ""). */
void fd_join(char *out, const char *path, const char *key);
/* "a string", "a number", ... for messages. */
const char *fd_type_name(const cJSON *v);
/* Refuse keys of obj not in the NULL-terminated known, and repeated keys. */
int fd_check_keys(const cJSON *obj, const char *path, const char *const known[], hd_reply *err);
/* A member a request cannot use, and why: "is not used by ..." */
typedef struct {
    const char *key;
    const char *why;
} fd_unused;
/* Refuse the first of the n members unused[] that obj has: a 400
   "invalid_value" naming path.key, its message the field and the why.  obj
   may be NULL (nothing to refuse). */
int fd_refuse_unused(const cJSON *obj, const char *path, const fd_unused unused[], int n,
                     hd_reply *err);
int fd_get_object(const cJSON *obj, const char *path, const char *key, const cJSON **out,
                  hd_reply *err);
/* A finite number (-0 read as 0); required: absent is an error. */
int fd_get_number(const cJSON *obj, const char *path, const char *key, int required, double *out,
                  hd_reply *err);
/* An integer within int (6, 6.0 and 6e0 are all 6). */
int fd_get_int(const cJSON *obj, const char *path, const char *key, int *out, hd_reply *err);
int fd_get_bool(const cJSON *obj, const char *path, const char *key, int *out, hd_reply *err);
/* The first of the n keys that obj has: a 400 "invalid_value" naming it,
   the message why (two ways of giving the same thing, mixed); 0 when obj
   has none. */
int fd_refuse_present(const cJSON *obj, const char *const keys[], int n, const char *why,
                      hd_reply *err);
/* key: [lo, hi] with 0 < lo < hi, both finite (obj's member at the top
   level). */
int fd_get_range(const cJSON *obj, const char *key, double *lo, double *hi, hd_reply *err);
/* One of the names name(0..count-1). */
int fd_get_choice(const cJSON *obj, const char *path, const char *key, int count,
                  const char *(*name)(int), int *out, hd_reply *err);

#endif
