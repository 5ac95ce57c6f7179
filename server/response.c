/*
 * response.c - solve response and error objects as JSON text, written
 * straight into one buffer (jsonw.h).
 *
 * Times are in tau and loads in units of P_E whatever the input; for a
 * physical request the SI values are added under names that say so
 * ("derived", "history_si", "..._s", "..._N", "..._ms").  Numbers are
 * written exactly (jsonutil.h); a non-finite value is written as null.
 * options.fields and options.history_series choose what is written
 * (output.h); by default everything is.
 */
#include "response.h"
#include "jsonw.h"

#include <stdlib.h>
#include <string.h>

static void put_params(jwriter *w, const ci_params *p)
{
    jw_obj(w, "params");
    jw_num(w, "m", p->m);
    jw_num(w, "v", p->v);
    jw_num(w, "e", p->e);
    jw_num(w, "alpha", p->alpha);
    jw_long(w, "N", p->N);
    if (p->eps_E > 0)
        jw_num(w, "eps_E", p->eps_E);
    jw_end_obj(w);
}

static void put_derived(jwriter *w, const ci_scales *sc)
{
    jw_obj(w, "derived");
    jw_num(w, "r_m", sc->r);
    jw_num(w, "c_ms", sc->c);
    jw_num(w, "m_c_kg", sc->m_c);
    jw_num(w, "eps_E", sc->eps_E);
    jw_num(w, "P_E_N", sc->P_E);
    jw_num(w, "w", sc->w);
    jw_num(w, "time_s", sc->time_s);
    jw_num(w, "disp_m", sc->disp_m);
    jw_num(w, "flex_m", sc->flex_m);
    jw_num(w, "vel_ms", sc->vel_ms);
    jw_num(w, "load_N", sc->load_N);
    jw_end_obj(w);
}

static void put_energy(jwriter *w, const char *name, const ci_energy *e)
{
    jw_obj(w, name);
    jw_num(w, "tau", e->tau);
    jw_num(w, "T_m", e->T_m);
    jw_num(w, "T_f", e->T_f);
    jw_num(w, "T_c", e->T_c);
    jw_num(w, "U_f", e->U_f);
    jw_num(w, "U_a", e->U_a);
    jw_num(w, "H", e->H);
    jw_end_obj(w);
}

static void put_contacts(jwriter *w, const ci_result *res)
{
    int n = res->n_contacts < CI_MAX_CONTACTS ? res->n_contacts : CI_MAX_CONTACTS;
    jw_arr(w, "contacts");
    for (int i = 0; i < n; i++) {
        jw_obj(w, NULL);
        jw_num(w, "start", res->contacts[i].start);
        jw_num(w, "end", res->contacts[i].end);
        jw_num(w, "peak_load", res->contacts[i].peak_load);
        jw_num(w, "tau_peak", res->contacts[i].tau_peak);
        jw_end_obj(w);
    }
    jw_end_arr(w);
}

static void put_warnings(jwriter *w, const ci_result *res)
{
    int n = res->n_warnings < CI_MAX_WARNINGS ? res->n_warnings : CI_MAX_WARNINGS;
    jw_arr(w, "warnings");
    for (int i = 0; i < n; i++)
        jw_str(w, NULL, res->warnings[i], CI_WARNING_LEN);
    jw_end_arr(w);
    /* warning_codes[i] names what warnings[i] says, for clients that match codes, not text */
    jw_arr(w, "warning_codes");
    for (int i = 0; i < n; i++)
        jw_str(w, NULL, ci_warning_name(res->warning_codes[i]), 64);
    jw_end_arr(w);
}

int hd_has_history(const ci_result *r)
{
    return r->n_hist > 0 && r->h_tau && r->h_u0 && r->h_du0 && r->h_f && r->h_P && r->h_P1 &&
           r->h_contact;
}

const double *hd_series_data(const ci_result *r, hd_series s)
{
    switch (s) {
    case HD_S_tau:
        return r->h_tau;
    case HD_S_u0:
        return r->h_u0;
    case HD_S_du0:
        return r->h_du0;
    case HD_S_f:
        return r->h_f;
    case HD_S_P:
        return r->h_P;
    case HD_S_P1:
        return r->h_P1;
    default:
        return NULL; /* contact is flags */
    }
}

double hd_series_scale(const ci_scales *sc, hd_series s)
{
    switch (s) {
    case HD_S_tau:
        return sc->time_s;
    case HD_S_u0:
        return sc->disp_m;
    case HD_S_du0:
        return sc->vel_ms;
    case HD_S_f:
        return sc->flex_m;
    case HD_S_P:
    case HD_S_P1:
        return sc->load_N;
    default:
        return 1;
    }
}

/* history (nondimensional) or, with sc, history_si. */
static void put_history(jwriter *w, const ci_result *r, const ci_scales *sc, unsigned series)
{
    jw_obj(w, sc ? "history_si" : "history");
    for (int s = 0; s < HD_S_COUNT; s++) {
        if (!((series >> s) & 1u))
            continue;
        const char *name = sc ? hd_series_si_name((hd_series)s) : hd_series_name((hd_series)s);
        if (s == HD_S_contact)
            jw_flag_array(w, name, r->h_contact, r->n_hist);
        else
            jw_num_array(w, name, hd_series_data(r, (hd_series)s), r->n_hist,
                         sc ? hd_series_scale(sc, (hd_series)s) : 1);
    }
    jw_end_obj(w);
}

static const char *cr_by(const ci_result *r)
{
    if (!r->cr_found)
        return "none";
    return r->cr_by_p1 ? "P1" : "P";
}

/* A number that is null when flag is 0. */
static void num_or_null(jwriter *w, const char *key, int flag, double x)
{
    if (flag)
        jw_num(w, key, x);
    else
        jw_null(w, key);
}

/* The answer's stages, each writing its members in the answer's order; a
   member is written when options.fields asks for it (output.h). */
#define WANT(f) hd_want(o, HD_F_##f)

/* Which model answered and how, the parameters and, for a physical request,
   the derived scales. */
static void put_identity(jwriter *w, const hd_solve_req *req, const ci_result *r,
                         const ci_scales *sc)
{
    const hd_output *o = &req->output;
    jw_str(w, "model", ci_model_name(r->model), 64);
    if (WANT(model_requested))
        jw_str(w, "model_requested", ci_model_name(req->model), 64);
    if (WANT(integrator) && r->model == CI_MODEL_FIRST_ORDER)
        jw_str(w, "integrator", ci_integrator_name(r->integrator), 64);
    if (WANT(reason))
        jw_str(w, "reason", r->reason, sizeof r->reason);
    if (WANT(error_estimate))
        num_or_null(w, "error_estimate", r->error_estimate >= 0.0, r->error_estimate);
    if (WANT(fe_elements) && r->model == CI_MODEL_FE)
        jw_long(w, "fe_elements", r->fe_elements);
    if (WANT(params))
        put_params(w, &req->params);
    if (WANT(derived) && sc)
        put_derived(w, sc);
}

/* C_R, how it was found, and the region. */
static void put_summary(jwriter *w, const hd_output *o, const ci_result *r)
{
    if (WANT(cr))
        jw_num(w, "cr", r->cr);
    if (WANT(cr_raw))
        jw_num(w, "cr_raw", r->cr_raw);
    if (WANT(cr_by))
        jw_str(w, "cr_by", cr_by(r), 8);
    if (WANT(tau_cr))
        jw_num(w, "tau_cr", r->tau_cr);
    if (WANT(region))
        jw_str(w, "region", ci_region_name(r->region), 64);
    if (WANT(cr_liftoff))
        jw_num(w, "cr_liftoff", r->cr_liftoff);
    if (WANT(tau_liftoff))
        jw_num(w, "tau_liftoff", r->tau_liftoff);
}

/* The peak loads (units of P_E) and when they occur. */
static void put_loads(jwriter *w, const hd_output *o, const ci_result *r)
{
    if (WANT(peak_load))
        jw_num(w, "peak_load", r->peak_load);
    if (WANT(tau_peak))
        jw_num(w, "tau_peak", r->tau_peak);
    if (WANT(peak_load_primary))
        jw_num(w, "peak_load_primary", r->peak_load_primary);
    if (WANT(tau_peak_primary))
        jw_num(w, "tau_peak_primary", r->tau_peak_primary);
    if (WANT(linear_peak_load))
        jw_num(w, "linear_peak_load", r->linear_peak_load);
}

/* The phases of the motion: deformation, contacts, rebounds, separation,
   the end of the solve. */
static void put_phases(jwriter *w, const hd_output *o, const ci_result *r)
{
    if (WANT(tau_deformation))
        num_or_null(w, "tau_deformation", r->deformation_found, r->tau_deformation);
    if (WANT(contacts))
        put_contacts(w, r);
    if (WANT(n_contacts))
        jw_long(w, "n_contacts", r->n_contacts);
    if (WANT(contacts_truncated))
        jw_bool(w, "contacts_truncated", r->n_contacts > CI_MAX_CONTACTS);
    if (WANT(rebounds))
        jw_long(w, "rebounds", r->rebounds);
    if (WANT(tau_separation))
        jw_num(w, "tau_separation", r->tau_separation);
    if (WANT(separated) && r->separated < 0)
        jw_null(w, "separated"); /* the model broke down first: unknown */
    else if (WANT(separated))
        jw_bool(w, "separated", r->separated);
    if (WANT(tau_proof))
        jw_num(w, "tau_proof", r->tau_proof);
    if (WANT(final_velocity))
        jw_num(w, "final_velocity", r->final_velocity);
    if (WANT(tau_end))
        jw_num(w, "tau_end", r->tau_end);
}

static void put_energies(jwriter *w, const hd_output *o, const ci_result *r)
{
    if (!WANT(energy))
        return;
    jw_obj(w, "energy");
    put_energy(w, "initial", &r->energy_initial);
    put_energy(w, "rebound", &r->energy_rebound);
    put_energy(w, "final", &r->energy_final);
    jw_num(w, "drift", r->energy_drift);
    jw_num(w, "damping_work", r->damping_work);
    jw_end_obj(w);
}

/* history and, for a physical request, history_si. */
static void put_histories(jwriter *w, const hd_output *o, const ci_result *r, const ci_scales *sc)
{
    if (!hd_has_history(r) || !o->series)
        return;
    if (WANT(history))
        put_history(w, r, NULL, o->series);
    if (WANT(history_si) && sc)
        put_history(w, r, sc, o->series);
}

/* A physical request's results in SI units (sc not NULL). */
static void put_physical_si(jwriter *w, const hd_output *o, const ci_result *r, const ci_scales *sc)
{
    if (WANT(peak_load_N))
        jw_num(w, "peak_load_N", r->peak_load * sc->load_N);
    if (WANT(peak_load_primary_N))
        jw_num(w, "peak_load_primary_N", r->peak_load_primary * sc->load_N);
    if (WANT(t_deformation_s))
        num_or_null(w, "t_deformation_s", r->deformation_found, r->tau_deformation * sc->time_s);
    if (WANT(t_separation_s))
        jw_num(w, "t_separation_s", r->tau_separation * sc->time_s);
    if (WANT(rebound_velocity_ms))
        jw_num(w, "rebound_velocity_ms", r->cr_raw * sc->vel_ms);
}

/* What the solve cost (compute_ms: wall time of the solve, ms). */
static void put_cost(jwriter *w, const hd_output *o, const ci_result *r, double compute_ms)
{
    if (!WANT(cost))
        return;
    jw_obj(w, "cost");
    jw_long(w, "steps", r->steps);
    jw_num(w, "step", r->step_used);
    jw_num(w, "step_limit", r->step_limit);
    jw_num(w, "compute_ms", compute_ms);
    jw_end_obj(w);
}

static void put_versions(jwriter *w, const hd_output *o, const ci_result *r)
{
    if (!WANT(versions))
        return;
    jw_obj(w, "versions");
    jw_str(w, "service", CI_VERSION, 64);
    jw_str(w, "model",
           r->model == CI_MODEL_LINEAR ? CI_MODEL_VERSION_LINEAR
           : r->model == CI_MODEL_FE   ? CI_MODEL_VERSION_FE
                                       : CI_MODEL_VERSION_FO,
           64);
    jw_end_obj(w);
}

#undef WANT

static void put_answer(jwriter *w, const hd_solve_req *req, const ci_result *r, double compute_ms)
{
    const ci_scales *sc = req->physical ? &req->scales : NULL;
    const hd_output *o = &req->output;

    jw_obj(w, NULL);
    put_identity(w, req, r, sc);
    put_summary(w, o, r);
    put_loads(w, o, r);
    put_phases(w, o, r);
    put_energies(w, o, r);
    put_warnings(w, r);
    put_histories(w, o, r, sc);
    if (sc)
        put_physical_si(w, o, r, sc);
    put_cost(w, o, r, compute_ms);
    jw_bool(w, "cached", 0);
    put_versions(w, o, r);
    jw_end_obj(w);
}

char *hd_solve_response(const hd_solve_req *req, const ci_result *r, double compute_ms)
{
    strbuf b = STRBUF_INIT;
    jwriter w;
    /* About 20 bytes per history number: one allocation for most answers. */
    size_t guess = 2048 + (hd_has_history(r) ? (size_t)r->n_hist * 7 * 20 : 0) +
                   (size_t)(r->n_contacts < CI_MAX_CONTACTS ? r->n_contacts : CI_MAX_CONTACTS) * 96;
    if (req->physical && hd_has_history(r))
        guess += (size_t)r->n_hist * 7 * 20;
    sb_reserve(&b, guess);
    jw_init(&w, &b);
    put_answer(&w, req, r, compute_ms);
    return sb_finish(&b);
}
