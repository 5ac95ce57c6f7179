/*
 * request.h - a solve request read, checked and written canonically
 * (request.c), and the readers the sweep and regions parsers share.
 */
#ifndef COLIMPACT_REQUEST_H
#define COLIMPACT_REQUEST_H

#include <stddef.h>

#include "colimpact/colimpact.h"
#include "colimpact/sweep.h"
#include "jsonw.h"
#include "output.h"
#include "reply.h"

#define HD_MAX_BODY (1024u * 1024u) /* bytes of a request body (413 above) */

/* The imperfection and the angle of a solve given as ranges [min, max]:
   e and alpha (params), or imperfection (m) and angle_deg (physical); the
   request's own values are the lows.  The answer is the worst case. */
#define HD_RANGE_SAMPLES 9 /* per ranged quantity, evenly spaced, ends included */
typedef struct {
    int on[2]; /* [0] e or imperfection, [1] alpha or angle_deg */
    double lo[2], hi[2];
} hd_ranges;

/* A validated solve request: everything ci_solve() needs, defaults filled. */
typedef struct {
    hd_ranges ranges;   /* given as ranges: the worst case is answered */
    ci_model model;     /* as requested; CI_MODEL_AUTO lets the core choose */
    ci_params params;   /* validated; derived from phys when physical != 0 */
    ci_options options; /* validated; damping resolved to c_u, c_f */
    int physical;       /* 1: the request gave "physical" (SI) input */
    ci_physical phys;   /* the SI input (when physical) */
    ci_scales scales;   /* nondimensional -> SI factors (when physical) */
    hd_output output;   /* what of the answer is written, and how */
} hd_solve_req;

/* Parse and validate a solve request.  Returns 0 with *req filled, or -1
   with *err set to the error reply (400, or 413 if len > HD_MAX_BODY; 500
   with a NULL body if even the error text could not be allocated); *err is
   untouched on success. */
int hd_parse_solve(const char *json, size_t len, hd_solve_req *req, hd_reply *err);

/* The shape of a stored solve answer (the cache keeps answer bodies):
   bumped whenever a member is added to or changed in every answer, so that
   rows written before miss instead of being served without it.  "2": the
   answer carries warning_codes. */
#define HD_ANSWER_VERSION "2"

/* Every member of x as the object "physical" (a cache key's). */
void hd_put_physical(jwriter *w, const ci_physical *x);

/* Canonical text of a validated request: fixed key order, every default
   written out, numbers in their shortest exact form, the service, model and
   answer versions included.  Two requests get the same text exactly when they ask
   the core the same question (key order, number spelling, omitted defaults
   and damping ratios versus coefficients do not matter).  malloc'd; NULL if
   out of memory. */
char *hd_canonical_request(const hd_solve_req *req);

/* The pieces of request parsing that the sweep and regions parsers share. */
struct cJSON;
/* Strict syntax (413 above HD_MAX_BODY, 400 bad_json) then cJSON; *root
   to be freed with cJSON_Delete.  0 or -1 with err set. */
int hd_parse_json(const char *json, size_t len, struct cJSON **root, hd_reply *err);
/* hd_parse_json, then the body must be an object with only the keys of
   the NULL-terminated keys (400 naming the first other).  0, or -1 with
   err set; *root, possibly set on failure too, is the caller's to delete. */
int hd_parse_request(const char *json, size_t len, const char *const keys[], struct cJSON **root,
                     hd_reply *err);
/* obj.key as a range [min, max] (two finite numbers, min <= max): replaced
   by min in obj, so that the parsers read the request at its low end; 1
   when it was a range, 0 when not, -1 with err set (field path.key). */
int hd_take_range(struct cJSON *obj, const char *path, const char *key, double *lo, double *hi,
                  hd_reply *err);
/* A params object at path (keys m, v, e, alpha, N, eps_E; m and v required
   except the one named optional, may be NULL).  No range checks. */
/* A request's physical object (SI) into *ph, checked for its members and
   their types (the core checks the values).  one_free 1: exactly one of
   mass and v0 must be absent (*free: CI_VARY_V when v0 is, CI_VARY_M when
   mass is); HD_PHYSICAL_PLANE: both (a map over mass and v0); 0: both are
   required.  -1 with err set on a failure. */
enum { HD_PHYSICAL_PLANE = 2 };
int hd_parse_physical(const struct cJSON *o, int one_free, ci_physical *ph, ci_vary *free,
                      hd_reply *err);
int hd_parse_params(const struct cJSON *o, const char *path, const char *optional, ci_params *p,
                    hd_reply *err);
/* The solve options object (o may be NULL: defaults), checked by the core.
   model: for auto and fe, options.tolerance is the target on C_R
   (ci_options.accuracy); otherwise the integrator's tolerance. */
int hd_parse_options(const struct cJSON *o, const ci_params *p, ci_model model, ci_options *opt,
                     hd_reply *err);

#endif
