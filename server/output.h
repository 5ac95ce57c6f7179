/*
 * output.h - what of a solve answer is written, and how: the output part of
 * a solve request (top-level "format", options.fields,
 * options.history_series) and the HTTP Accept header.
 *
 * These choose the shape of the answer only; the core computes the same
 * whatever they say.  A request that gives none of them is answered as
 * before they existed, byte for byte, under the same cache key.
 *
 *   "format": "json" (default) | "csv"   csv: the history table, one row
 *             | "svg"                    per sample, a header line, SI
 *                                        columns after the others when
 *                                        the request was physical; svg:
 *                                        the history as a picture
 *   options.fields: ["cr", "region", ...]   the top-level members written
 *                                        (model, warnings and cached are
 *                                        always written; a member that does
 *                                        not apply to the answer stays out)
 *   options.history_series: ["tau", "P", ...]   the series of history,
 *                                        history_si and the csv columns
 *
 * No global mutable state.
 */
#ifndef COLIMPACT_OUTPUT_H
#define COLIMPACT_OUTPUT_H

#include <stdint.h>

struct cJSON;

typedef enum { HD_FORMAT_JSON = 0, HD_FORMAT_CSV = 1, HD_FORMAT_SVG = 2 } hd_format;

/* The top-level members of a solve answer, in the order they are written. */
// clang-format off
#define HD_ANSWER_FIELDS(X)                                                                 \
    X(model) X(model_requested) X(integrator) X(reason) X(error_estimate) X(fe_elements)    \
    X(params) X(derived) X(cr) X(cr_raw) X(cr_by) X(tau_cr) X(region) X(cr_liftoff)         \
    X(tau_liftoff) X(peak_load) X(tau_peak) X(peak_load_primary) X(tau_peak_primary)        \
    X(linear_peak_load) X(tau_deformation) X(contacts) X(n_contacts) X(contacts_truncated)  \
    X(rebounds) X(tau_separation) X(separated) X(tau_proof) X(final_velocity) X(tau_end)    \
    X(energy) X(warnings) X(history) X(history_si) X(peak_load_N) X(peak_load_primary_N)    \
    X(t_deformation_s) X(t_separation_s) X(rebound_velocity_ms) X(cost) X(cached)           \
    X(versions)
// clang-format on

#define HD_FIELD_ENUM(name) HD_F_##name,
typedef enum { HD_ANSWER_FIELDS(HD_FIELD_ENUM) HD_F_COUNT } hd_field;
#undef HD_FIELD_ENUM

/* The history series, in the order they are written. */
typedef enum {
    HD_S_tau,
    HD_S_u0,
    HD_S_du0,
    HD_S_f,
    HD_S_P,
    HD_S_P1,
    HD_S_contact,
    HD_S_COUNT
} hd_series;

#define HD_FIELDS_ALL ((UINT64_C(1) << HD_F_COUNT) - 1)
#define HD_SERIES_ALL ((1u << HD_S_COUNT) - 1)
/* Written whatever options.fields says. */
#define HD_FIELDS_ALWAYS                                                                           \
    ((UINT64_C(1) << HD_F_model) | (UINT64_C(1) << HD_F_warnings) | (UINT64_C(1) << HD_F_cached))

typedef struct {
    int format_given; /* "format" was in the request */
    hd_format format;
    int fields_given; /* options.fields was in the request */
    uint64_t fields;  /* bit HD_F_x set: member x is written */
    int series_given; /* options.history_series was in the request */
    unsigned series;  /* bit HD_S_x set: series x is written */
} hd_output;

/* The default: JSON, every member, every series. */
void hd_output_default(hd_output *o);

/* 1 when member f / series s is to be written. */
static inline int hd_want(const hd_output *o, hd_field f)
{
    return (o->fields >> f) & 1u;
}
static inline int hd_want_series(const hd_output *o, hd_series s)
{
    return (o->series >> s) & 1u;
}

/* Names as written ("cr", "tau", ...). */
const char *hd_field_name(hd_field f);
const char *hd_series_name(hd_series s);
/* The SI name of a series in history_si and the csv ("t_s", "u0_m", ...). */
const char *hd_series_si_name(hd_series s);

/* The Accept header's choice: HD_FORMAT_CSV when text/csv is preferred
   (highest q) over application/json and *, HD_FORMAT_SVG when
   image/svg+xml is (csv winning a tie), else HD_FORMAT_JSON.  accept may
   be NULL. */
hd_format hd_format_from_accept(const char *accept);

#endif
