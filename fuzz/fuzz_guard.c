/*
 * fuzz_guard.c - what the harnesses refuse that the work budget cannot
 * (fuzz.h).
 *
 * The harnesses run every input under the service's own work budget
 * (fuzz_budget_begin): requests whose computation is estimated over it
 * are refused by the handlers themselves (422 limit_exceeded), those that
 * run past its deadline are stopped (503 deadline_exceeded).  That covers
 * everything this guard used to stand in for: max_steps, a small step, a
 * long tau_end, a tight tolerance, finite elements by bays x elements,
 * eps_E, a mesh refined to a tolerance, sweep points, region grids and
 * tol_m, a batch's items (they share one budget).
 *
 * What the budget does not count is the answer: it bounds the core's
 * computation, not the writing of what it returns.  So two rules stay, by
 * member name wherever it is in the document (a batch's items, a sweep's
 * options):
 *
 *   history  > 20000   samples of the answer's history: 20 series each,
 *                      written as JSON and again as CSV (100000: 6 s under
 *                      the sanitizers, fuzz/slow/solve/history_100000.json;
 *                      its computation is estimated at a few ms)
 *   requests > 16      items of a batch: every item's answer is written
 *                      (1000 items with a 400-sample history each: 50 MB)
 */
#include "fuzz.h"

#include <cjson/cJSON.h>
#include <string.h>

#ifndef FUZZ_NO_GUARD

#define GUARD_HISTORY_MAX 20000
#define GUARD_ITEMS_MAX   16

/* 0 when a member of o (recursively) asks for too large an answer. */
static int walk(const cJSON *o, int depth)
{
    if (depth > 64)
        return 1; /* the parser refuses deeper documents itself */
    for (const cJSON *c = o->child; c; c = c->next) {
        if (c->string && cJSON_IsNumber(c) && strcmp(c->string, "history") == 0 &&
            !(c->valuedouble <= GUARD_HISTORY_MAX))
            return 0;
        if (c->string && cJSON_IsArray(c) && strcmp(c->string, "requests") == 0 &&
            cJSON_GetArraySize(c) > GUARD_ITEMS_MAX)
            return 0;
        if (!walk(c, depth + 1))
            return 0;
    }
    return 1;
}

int fuzz_affordable(const uint8_t *data, size_t size, fg_kind kind)
{
    (void)kind;
    cJSON *root = cJSON_ParseWithLength((const char *)data, size);
    if (!root)
        return 1;
    int ok = walk(root, 0);
    cJSON_Delete(root);
    return ok;
}

#else

int fuzz_affordable(const uint8_t *data, size_t size, fg_kind kind)
{
    (void)data;
    (void)size;
    (void)kind;
    return 1;
}

#endif
