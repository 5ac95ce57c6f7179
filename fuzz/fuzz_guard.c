/*
 * fuzz_guard.c - the harnesses' stand-in for the work budget (fuzz.h).
 *
 * A request may legally ask for work that takes far longer than a fuzz
 * input may (a solve of 20 million steps, 256 elements on each of 1000
 * bays, a 400 x 400 region grid, a sweep of 10000 points, a batch of 1000
 * items).  Until the service bounds the work of one request itself (issue
 * 11, the work budget), the guard refuses such requests before they are
 * run, so that the fuzzers spend their time on the parsers, the
 * validation and the answers rather than waiting on known-slow solves.
 *
 * The test is by member name, wherever it is in the document (a batch's
 * items, a sweep's fixed and options, a regions request's options): the
 * names mean the same thing everywhere.  Bounds (measured under ASan +
 * UBSan on the CI machine's class of cores, each well under a second):
 *
 *   history     > 20000          the answer's size (20 series each)
 *   max_steps   > 200000         steps of one solve (default 2000000)
 *   step        < 1e-3           a fixed step: tau_end / step steps
 *   tau_end     > 200            the end of the run
 *   tolerance   < 1e-10          adaptive / rk4 accuracy
 *   fe_elements > 32             elements per bay
 *   model "fe" with N x fe_elements (default 8) > 64, or eps_E < 1e-4:
 *                                the work grows as the square of the
 *                                elements (8 x 8: 0.6 s; 8 bays x 64: 9 s)
 *   points      > 40, values [>40 numbers]   sweep points
 *   grid        [> 40 nodes]     region grid per axis (default 61 x 25
 *                                is left alone: only larger grids refused)
 *   tol_m       < 1e-4           region refinement
 *   eps_E       > 0.05           auto then picks fe with its mesh refined
 *                                to accuracy (eps_E 0.5: 1 s optimised,
 *                                over 10 s under the sanitizers); for a
 *                                physical input, (N pi r / L)^2
 *   arrays      > 16 items       batch items
 *   "fe" with a tolerance and no fe_elements: the mesh doubled to
 *                                accuracy (up to 64 elements per bay)
 */
#include "fuzz.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#ifndef FUZZ_NO_GUARD

typedef struct {
    const char *key;
    double min, max; /* affordable when min <= value <= max */
} bound;

static const bound bounds[] = {
    {"history", -1e300, 20000},  {"max_steps", -1e300, 200000}, {"step", 1e-3, 1e300},
    {"tau_end", -1e300, 200},    {"tolerance", 1e-10, 1e300},   {"fe_elements", -1e300, 32},
    {"points", -1e300, 40},      {"tol_m", 1e-4, 1e300},        {"eps_E", -1e300, 0.05},
};

static double num(const cJSON *o, const char *key, double dflt)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : dflt;
}

/* The Euler strain of a physical input, (N pi r / L)^2 (core/params.c). */
static double physical_eps_E(const cJSON *ph)
{
    double A = num(ph, "A", 1), I = num(ph, "I", -1), r = num(ph, "r", 0);
    if (I > 0 && A > 0)
        r = sqrt(I / A);
    double x = num(ph, "N", 1) * 3.141592653589793 * r / num(ph, "L", 1);
    return x * x;
}

/* 0 when a member of o (recursively) asks for too much. */
static int walk(const cJSON *o, int depth)
{
    if (depth > 64)
        return 1; /* the parser refuses deeper documents itself */
    if (cJSON_IsArray(o) && cJSON_GetArraySize(o) > 16)
        return 0;
    if (cJSON_IsObject(o)) {
        const cJSON *model = cJSON_GetObjectItemCaseSensitive(o, "model");
        if (cJSON_IsString(model) && strcmp(model->valuestring, "fe") == 0) {
            const cJSON *opt = cJSON_GetObjectItemCaseSensitive(o, "options");
            if (!cJSON_GetObjectItemCaseSensitive(opt, "fe_elements") &&
                cJSON_GetObjectItemCaseSensitive(opt, "tolerance"))
                return 0; /* the mesh doubled to accuracy */
            /* fe work grows as the square of the elements (bays x
               elements per bay: the step shrinks with the element) and
               as eps_E falls */
            double per_bay = num(opt, "fe_elements", 8);
            const char *sec[2] = {"params", "physical"};
            for (int k = 0; k < 2; k++) {
                const cJSON *p = cJSON_GetObjectItemCaseSensitive(o, sec[k]);
                if (num(p, "N", 1) * per_bay > 64 || num(p, "eps_E", 1) < 1e-4)
                    return 0;
            }
        }
    }
    if (cJSON_IsObject(o)) {
        /* auto picks fe, its mesh refined to accuracy, for a large eps_E */
        const cJSON *ph = cJSON_GetObjectItemCaseSensitive(o, "physical");
        if (cJSON_IsObject(ph) && physical_eps_E(ph) > 0.05)
            return 0;
    }
    for (const cJSON *c = o->child; c; c = c->next) {
        if (c->string && cJSON_IsNumber(c)) {
            for (size_t i = 0; i < sizeof bounds / sizeof bounds[0]; i++)
                if (strcmp(c->string, bounds[i].key) == 0 &&
                    !(c->valuedouble >= bounds[i].min && c->valuedouble <= bounds[i].max))
                    return 0;
        }
        if (c->string && strcmp(c->string, "grid") == 0 && cJSON_IsArray(c))
            for (const cJSON *g = c->child; g; g = g->next)
                if (cJSON_IsNumber(g) && g->valuedouble > 40)
                    return 0;
        if (c->string && strcmp(c->string, "values") == 0 && cJSON_IsArray(c) &&
            cJSON_GetArraySize(c) > 40)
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
