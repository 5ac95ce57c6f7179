/*
 * response.c - solve response and error objects as JSON text.
 *
 * Times are in tau and loads in units of P_E whatever the input; for a
 * physical request the SI values are added under names that say so
 * ("derived", "history_si", "..._s", "..._N", "..._ms").  Numbers are
 * written exactly (jsonutil.h); a non-finite value is written as null.
 */
#include "handler.h"
#include "jsonutil.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int add_params(cJSON *o, const ci_params *p)
{
    cJSON *pp = ju_add_object(o, "params");
    int fail = !pp;
    if (pp) {
        fail |= ju_add_number(pp, "m", p->m);
        fail |= ju_add_number(pp, "v", p->v);
        fail |= ju_add_number(pp, "e", p->e);
        fail |= ju_add_number(pp, "alpha", p->alpha);
        fail |= ju_add_long(pp, "N", p->N);
        if (p->eps_E > 0)
            fail |= ju_add_number(pp, "eps_E", p->eps_E);
    }
    return fail;
}

static int add_derived(cJSON *o, const ci_scales *sc)
{
    cJSON *d = ju_add_object(o, "derived");
    int fail = !d;
    if (d) {
        fail |= ju_add_number(d, "r_m", sc->r);
        fail |= ju_add_number(d, "c_ms", sc->c);
        fail |= ju_add_number(d, "m_c_kg", sc->m_c);
        fail |= ju_add_number(d, "eps_E", sc->eps_E);
        fail |= ju_add_number(d, "P_E_N", sc->P_E);
        fail |= ju_add_number(d, "w", sc->w);
        fail |= ju_add_number(d, "time_s", sc->time_s);
        fail |= ju_add_number(d, "disp_m", sc->disp_m);
        fail |= ju_add_number(d, "flex_m", sc->flex_m);
        fail |= ju_add_number(d, "vel_ms", sc->vel_ms);
        fail |= ju_add_number(d, "load_N", sc->load_N);
    }
    return fail;
}

static int add_energy(cJSON *o, const char *name, const ci_energy *e)
{
    cJSON *x = ju_add_object(o, name);
    int fail = !x;
    if (x) {
        fail |= ju_add_number(x, "tau", e->tau);
        fail |= ju_add_number(x, "T_m", e->T_m);
        fail |= ju_add_number(x, "T_f", e->T_f);
        fail |= ju_add_number(x, "T_c", e->T_c);
        fail |= ju_add_number(x, "U_f", e->U_f);
        fail |= ju_add_number(x, "U_a", e->U_a);
        fail |= ju_add_number(x, "H", e->H);
    }
    return fail;
}

static int add_contacts(cJSON *o, const ci_result *res)
{
    int n = res->n_contacts < CI_MAX_CONTACTS ? res->n_contacts : CI_MAX_CONTACTS;
    cJSON *a = ju_add_array(o, "contacts");
    int fail = !a;
    for (int i = 0; a && i < n; i++) {
        cJSON *c = cJSON_CreateObject();
        if (!c || !cJSON_AddItemToArray(a, c)) {
            cJSON_Delete(c);
            return -1;
        }
        fail |= ju_add_number(c, "start", res->contacts[i].start);
        fail |= ju_add_number(c, "end", res->contacts[i].end);
        fail |= ju_add_number(c, "peak_load", res->contacts[i].peak_load);
        fail |= ju_add_number(c, "tau_peak", res->contacts[i].tau_peak);
    }
    fail |= ju_add_long(o, "n_contacts", res->n_contacts);
    fail |= ju_add_bool(o, "contacts_truncated", res->n_contacts > CI_MAX_CONTACTS);
    return fail;
}

static int add_warnings(cJSON *o, const ci_result *res)
{
    int n = res->n_warnings < CI_MAX_WARNINGS ? res->n_warnings : CI_MAX_WARNINGS;
    cJSON *a = ju_add_array(o, "warnings");
    int fail = !a;
    for (int i = 0; a && i < n; i++) {
        size_t len = strnlen(res->warnings[i], CI_WARNING_LEN);
        char text[CI_WARNING_LEN + 1];
        memcpy(text, res->warnings[i], len);
        text[len] = '\0';
        cJSON *s = cJSON_CreateString(text);
        if (!s || !cJSON_AddItemToArray(a, s)) {
            cJSON_Delete(s);
            return -1;
        }
    }
    return fail;
}

static int has_history(const ci_result *r)
{
    return r->n_hist > 0 && r->h_tau && r->h_u0 && r->h_du0 && r->h_f && r->h_P && r->h_P1 &&
           r->h_contact;
}

/* history (nondimensional) and, with sc, history_si. */
static int add_history(cJSON *o, const ci_result *r, const ci_scales *sc)
{
    int n = r->n_hist, fail;
    cJSON *h = ju_add_object(o, sc ? "history_si" : "history");
    if (!h)
        return -1;
    fail = ju_add_number_array(h, sc ? "t_s" : "tau", r->h_tau, n, sc ? sc->time_s : 1);
    fail |= ju_add_number_array(h, sc ? "u0_m" : "u0", r->h_u0, n, sc ? sc->disp_m : 1);
    fail |= ju_add_number_array(h, sc ? "du0_ms" : "du0", r->h_du0, n, sc ? sc->vel_ms : 1);
    fail |= ju_add_number_array(h, sc ? "f_m" : "f", r->h_f, n, sc ? sc->flex_m : 1);
    fail |= ju_add_number_array(h, sc ? "P_N" : "P", r->h_P, n, sc ? sc->load_N : 1);
    fail |= ju_add_number_array(h, sc ? "P1_N" : "P1", r->h_P1, n, sc ? sc->load_N : 1);
    fail |= ju_add_flag_array(h, "contact", r->h_contact, n);
    return fail;
}

static int add_si_scalars(cJSON *o, const ci_result *r, const ci_scales *sc)
{
    int fail = ju_add_number(o, "peak_load_N", r->peak_load * sc->load_N);
    fail |= ju_add_number(o, "peak_load_primary_N", r->peak_load_primary * sc->load_N);
    if (r->deformation_found)
        fail |= ju_add_number(o, "t_deformation_s", r->tau_deformation * sc->time_s);
    else
        fail |= !cJSON_AddNullToObject(o, "t_deformation_s");
    fail |= ju_add_number(o, "t_separation_s", r->tau_separation * sc->time_s);
    fail |= ju_add_number(o, "rebound_velocity_ms", r->cr_raw * sc->vel_ms);
    return fail;
}

static const char *cr_by(const ci_result *r)
{
    if (!r->cr_found)
        return "none";
    return r->cr_by_p1 ? "P1" : "P";
}

char *hd_solve_response(const hd_solve_req *req, const ci_result *r, double compute_ms)
{
    const ci_scales *sc = req->physical ? &req->scales : NULL;
    cJSON *o = cJSON_CreateObject(), *en, *cost, *ver;
    char *text = NULL;
    int fail = 0;

    if (!o)
        return NULL;
    fail |= ju_add_string(o, "model", ci_model_name(r->model), 64);
    fail |= ju_add_string(o, "model_requested", ci_model_name(req->model), 64);
    if (r->model == CI_MODEL_FIRST_ORDER)
        fail |= ju_add_string(o, "integrator", ci_integrator_name(r->integrator), 64);
    fail |= ju_add_string(o, "reason", r->reason, sizeof r->reason);
    if (r->error_estimate >= 0.0)
        fail |= ju_add_number(o, "error_estimate", r->error_estimate);
    else
        fail |= !cJSON_AddNullToObject(o, "error_estimate");
    if (r->model == CI_MODEL_FE)
        fail |= ju_add_long(o, "fe_elements", r->fe_elements);
    fail |= add_params(o, &req->params);
    if (sc)
        fail |= add_derived(o, sc);

    fail |= ju_add_number(o, "cr", r->cr);
    fail |= ju_add_number(o, "cr_raw", r->cr_raw);
    fail |= ju_add_string(o, "cr_by", cr_by(r), 8);
    fail |= ju_add_number(o, "tau_cr", r->tau_cr);
    fail |= ju_add_string(o, "region", ci_region_name(r->region), 64);
    fail |= ju_add_number(o, "cr_liftoff", r->cr_liftoff);
    fail |= ju_add_number(o, "tau_liftoff", r->tau_liftoff);

    fail |= ju_add_number(o, "peak_load", r->peak_load);
    fail |= ju_add_number(o, "tau_peak", r->tau_peak);
    fail |= ju_add_number(o, "peak_load_primary", r->peak_load_primary);
    fail |= ju_add_number(o, "tau_peak_primary", r->tau_peak_primary);
    fail |= ju_add_number(o, "linear_peak_load", r->linear_peak_load);

    if (r->deformation_found)
        fail |= ju_add_number(o, "tau_deformation", r->tau_deformation);
    else
        fail |= !cJSON_AddNullToObject(o, "tau_deformation");
    fail |= add_contacts(o, r);
    fail |= ju_add_long(o, "rebounds", r->rebounds);
    fail |= ju_add_number(o, "tau_separation", r->tau_separation);
    fail |= ju_add_bool(o, "separated", r->separated);
    fail |= ju_add_number(o, "tau_proof", r->tau_proof);
    fail |= ju_add_number(o, "final_velocity", r->final_velocity);
    fail |= ju_add_number(o, "tau_end", r->tau_end);

    fail |= !(en = ju_add_object(o, "energy"));
    if (en) {
        fail |= add_energy(en, "initial", &r->energy_initial);
        fail |= add_energy(en, "rebound", &r->energy_rebound);
        fail |= add_energy(en, "final", &r->energy_final);
        fail |= ju_add_number(en, "drift", r->energy_drift);
        fail |= ju_add_number(en, "damping_work", r->damping_work);
    }
    fail |= add_warnings(o, r);

    if (has_history(r)) {
        fail |= add_history(o, r, NULL);
        if (sc)
            fail |= add_history(o, r, sc);
    }
    if (sc)
        fail |= add_si_scalars(o, r, sc);

    fail |= !(cost = ju_add_object(o, "cost"));
    if (cost) {
        fail |= ju_add_long(cost, "steps", r->steps);
        fail |= ju_add_number(cost, "step", r->step_used);
        fail |= ju_add_number(cost, "step_limit", r->step_limit);
        fail |= ju_add_number(cost, "compute_ms", compute_ms);
    }
    fail |= ju_add_bool(o, "cached", 0);
    fail |= !(ver = ju_add_object(o, "versions"));
    if (ver) {
        fail |= ju_add_string(ver, "service", CI_VERSION, 64);
        fail |= ju_add_string(ver, "model",
                              r->model == CI_MODEL_LINEAR ? CI_MODEL_VERSION_LINEAR
                              : r->model == CI_MODEL_FE   ? CI_MODEL_VERSION_FE
                                                          : CI_MODEL_VERSION_FO,
                              64);
    }

    if (!fail)
        text = cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    return text;
}

char *hd_error_body(const char *code, const char *message, const char *field)
{
    cJSON *o = cJSON_CreateObject(), *e;
    char *text = NULL;
    int fail;
    if (!o)
        return NULL;
    fail = !(e = ju_add_object(o, "error"));
    if (e) {
        fail |= ju_add_string(e, "code", code, 64);
        fail |= ju_add_string(e, "message", message ? message : "", 1024);
        fail |= ju_add_string_or_null(e, "field", field, 160);
    }
    if (!fail)
        text = cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    return text;
}
