/* results.c - the results every solve reports (docs/model.md, what a solve reports), built
 * from the events and steps any model reports: C_R, region, peaks, phases,
 * contacts, rebounds, energies, drift, warnings and the sampled history. */
#include "core_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rec_energy_at(const rec_state *r, const rec_point *pt, ci_energy *en)
{
    double v2 = r->v * r->v;
    en->tau = pt->tau;
    en->T_m = 0.5 * r->m * v2 * pt->du0 * pt->du0;
    en->T_f = 0.25 * v2 * pt->df * pt->df;
    en->T_c = r->s * r->a * v2 * pt->du0 * pt->df;
    en->U_f = 0.25 * (pt->f - r->e) * (pt->f - r->e);
    en->U_a = 0.5 * pt->P * pt->P;
    en->H = en->T_m + en->T_f + en->T_c + en->U_f + en->U_a;
}

ci_status rec_init(rec_state *r, ci_result *res, const ci_params *p, const ci_options *o,
                   double tau_hist_end, ci_error *err)
{
    const int n_hist = o->history;
    memset(r, 0, sizeof *r);
    memset(res, 0, sizeof *res);
    r->res = res;
    r->m = p->m;
    r->v = p->v;
    r->e = p->e;
    r->a = p->alpha;
    r->s = (p->N % 2 == 0) ? 1.0 : -1.0;
    r->drift_reset_on_contact = p->alpha != 0.0;
    r->cr_only = o->cr_only;
    rec_point p0 = {0.0, 0.0, -1.0, p->e, 2.0 * p->alpha, 0.0, 0.0, 1};
    rec_energy_at(r, &p0, &res->energy_initial);
    r->H0 = res->energy_initial.H;
    r->H_ref = r->H0;
    r->in_contact = 1;
    res->n_contacts = 1;
    res->contacts[0].start = 0.0;
    if (n_hist > 0) {
        if (n_hist < 2 || n_hist > CI_HISTORY_MAX)
            return err_fail(err, CI_EINVAL, "options.history", "history must be 0 or in [2, %d]",
                            CI_HISTORY_MAX);
        size_t n = (size_t)n_hist;
        double *blk = malloc(n * (6 * sizeof(double) + 1));
        if (!blk)
            return err_fail(err, CI_ENOMEM, "options.history", "cannot allocate %d samples",
                            n_hist);
        res->h_tau = blk;
        res->h_u0 = blk + n;
        res->h_du0 = blk + 2 * n;
        res->h_f = blk + 3 * n;
        res->h_P = blk + 4 * n;
        res->h_P1 = blk + 5 * n;
        res->h_contact = (unsigned char *)(blk + 6 * n);
        res->n_hist = n_hist;
        r->hist_dt = tau_hist_end / (n_hist - 1);
    }
    return CI_OK;
}

void ci_result_free(ci_result *res)
{
    if (!res)
        return;
    free(res->h_tau); /* one block holds every history array */
    res->h_tau = res->h_u0 = res->h_du0 = res->h_f = res->h_P = res->h_P1 = NULL;
    res->h_contact = NULL;
    res->n_hist = 0;
}

void rec_warn(ci_result *res, ci_warning_code code, const char *fmt, ...)
{
    if (res->n_warnings >= CI_MAX_WARNINGS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(res->warnings[res->n_warnings], CI_WARNING_LEN, fmt, ap);
    va_end(ap);
    res->warning_codes[res->n_warnings] = code;
    res->n_warnings++;
}

/* Indexed by code; tests/test_warnings.c checks that every code has its own. */
static const char *const warning_names[CI_WARN_COUNT] = {
    [CI_WARN_LINEAR_IGNORES_DAMPING] = "linear_ignores_damping",
    [CI_WARN_LINEAR_IGNORES_NONLINEARITY] = "linear_ignores_nonlinearity",
    [CI_WARN_ALPHA_NOT_SMALL] = "alpha_not_small",
    [CI_WARN_ALPHA_F_BEYOND_BOUND] = "alpha_f_beyond_bound",
    [CI_WARN_AXIAL_WAVE_NOT_SMALL] = "axial_wave_not_small",
    [CI_WARN_FEW_AXIAL_TRANSITS] = "few_axial_transits",
    [CI_WARN_SEPARATION_NOT_PROVEN] = "separation_not_proven",
    [CI_WARN_STEP_ABOVE_STABILITY_LIMIT] = "step_above_stability_limit",
    [CI_WARN_END_NEVER_LEFT_WALL] = "end_never_left_wall",
    [CI_WARN_CONTACTS_TRUNCATED] = "contacts_truncated",
    [CI_WARN_TOLERANCE_NOT_MET] = "tolerance_not_met",
    [CI_WARN_NO_ERROR_BOUND] = "no_error_bound",
    [CI_WARN_FE_MESH_TOLERANCE_NOT_MET] = "fe_mesh_tolerance_not_met",
    [CI_WARN_FE_MESH_TOO_COARSE_TO_BUCKLE] = "fe_mesh_too_coarse_to_buckle",
    [CI_WARN_FE_NO_GEOMETRIC_TERM_BUCKLES_LATE] = "fe_no_geometric_term_buckles_late",
    [CI_WARN_FE_ELEMENT_ROTATION_LARGE] = "fe_element_rotation_large",
    [CI_WARN_FE_STOPPED_ELEMENT_ROTATION] = "fe_stopped_element_rotation",
    [CI_WARN_FE_LATE_RESPONSE_DIVERGED] = "fe_late_response_diverged",
    [CI_WARN_FE_ENERGY_BALANCE_OFF] = "fe_energy_balance_off",
    [CI_WARN_FE_COLUMN_FOLDED] = "fe_column_folded",
    [CI_WARN_SEPARATION_NOT_REACHED] = "separation_not_reached",
    [CI_WARN_CR_SEPARATION_NEAR_THRESHOLD] = "cr_separation_near_threshold",
    [CI_WARN_SHORT_SEPARATIONS_MERGED_NEAR_THRESHOLD] = "short_separations_merged_near_threshold",
    [CI_WARN_SHORT_SEPARATIONS_MERGED] = "short_separations_merged",
    [CI_WARN_SEPARATION_JUDGED_FROM_MOTION] = "separation_judged_from_motion",
    [CI_WARN_BREAKDOWN_AFTER_CR] = "breakdown_after_cr",
};

const char *ci_warning_name(ci_warning_code c)
{
    if ((int)c < 0 || (int)c >= CI_WARN_COUNT)
        return "unknown";
    return warning_names[c] ? warning_names[c] : "unknown";
}

void rec_contact_start(rec_state *r, const rec_point *pt)
{
    ci_result *res = r->res;
    r->in_contact = 1;
    res->n_contacts++;
    ci_contact *c = current_contact(r);
    if (c) {
        c->start = pt->tau;
        c->end = pt->tau;
        c->peak_load = 0.0;
        c->tau_peak = pt->tau;
    }
    if (r->drift_reset_on_contact)
        r->H_ref = rec_H(r, pt) + res->damping_work;
}

void rec_contact_end(rec_state *r, const rec_point *pt)
{
    ci_result *res = r->res;
    ci_contact *c = current_contact(r);
    if (c)
        c->end = pt->tau;
    r->in_contact = 0;
    res->rebounds++;
    res->tau_separation = pt->tau;
    if (!r->liftoff_done) {
        r->liftoff_done = 1;
        res->cr_liftoff = pt->du0;
        res->tau_liftoff = pt->tau;
        rec_energy_at(r, pt, &res->energy_rebound);
    }
    if (!r->cr_done) {
        r->cr_done = 1;
        res->cr_found = 1;
        res->cr_by_p1 = 0;
        res->cr_raw = pt->du0;
        res->tau_cr = pt->tau;
    }
}

void rec_p1_zero(rec_state *r, const rec_point *pt)
{
    if (r->cr_done)
        return;
    r->cr_done = 1;
    r->res->cr_found = 1;
    r->res->cr_by_p1 = 1;
    r->res->cr_raw = pt->du0;
    r->res->tau_cr = pt->tau;
}

void rec_velocity_zero(rec_state *r, const rec_point *pt)
{
    if (r->res->deformation_found)
        return;
    r->res->deformation_found = 1;
    r->res->tau_deformation = pt->tau;
}

void rec_step(rec_state *r, const rec_point *pt, double damping_work)
{
    rec_step_h(r, pt->contact, rec_H(r, pt), damping_work);
}

int rec_want_sample(const rec_state *r, double *tau)
{
    if (r->hist_next >= r->res->n_hist)
        return 0;
    *tau = (r->hist_next == r->res->n_hist - 1) ? r->hist_dt * (r->res->n_hist - 1)
                                                : r->hist_dt * r->hist_next;
    return 1;
}

void rec_sample(rec_state *r, const rec_point *pt)
{
    ci_result *res = r->res;
    int i = r->hist_next++;
    res->h_tau[i] = pt->tau;
    res->h_u0[i] = pt->u0;
    res->h_du0[i] = pt->du0;
    res->h_f[i] = pt->f;
    res->h_P[i] = pt->P;
    res->h_P1[i] = pt->P1;
    res->h_contact[i] = (unsigned char)(pt->contact != 0);
}

void rec_finish(rec_state *r, const rec_point *last)
{
    ci_result *res = r->res;
    res->final_velocity = last->du0;
    res->tau_end = last->tau;
    rec_energy_at(r, last, &res->energy_final);
    if (r->in_contact) {
        ci_contact *c = current_contact(r);
        if (c)
            c->end = last->tau;
    }
    if (!res->cr_found) {
        res->cr_raw = last->du0;
        res->tau_cr = last->tau;
        rec_warn(res, CI_WARN_END_NEVER_LEFT_WALL,
                 "the column end never left the wall up to tau = %.6g: C_R is the mass "
                 "velocity there",
                 last->tau);
    }
    res->cr = fmin(1.0, fmax(0.0, res->cr_raw));
    res->region = ci_region_of(res->cr_raw);
    if (res->n_contacts > CI_MAX_CONTACTS)
        rec_warn(res, CI_WARN_CONTACTS_TRUNCATED,
                 "%d contact intervals; only the first %d are itemised", res->n_contacts,
                 CI_MAX_CONTACTS);
    /* Samples lost to rounding at the very end take the last point. */
    double ts;
    while (rec_want_sample(r, &ts) && ts - last->tau <= 1e-9 * (1.0 + last->tau)) {
        rec_point p = *last;
        p.tau = ts;
        rec_sample(r, &p);
    }
    res->n_hist = r->hist_next < res->n_hist ? r->hist_next : res->n_hist;
}
