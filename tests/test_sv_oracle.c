/* test_sv_oracle.c - the exact rod/tail-mass/wall solution (sv_oracle.c)
 * against its closed forms, conservation laws and an independent march. */
#include "sv_oracle.h"

#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <math.h>
#include <stdlib.h>

TestSuite(sv_oracle);

/* A steel rod: L = 0.5 m, E = 210 GPa, rho = 7850 kg/m^3, A = 1 cm^2, v0 = 2 m/s. */
#define SV_E    210e9
#define SV_RHO  7850.0
#define SV_AREA 1e-4
#define SV_LEN  0.5
#define SV_V0   2.0

static sv_rod steel(double ratio)
{
    double c = sqrt(SV_E / SV_RHO);
    sv_rod r = {SV_LEN, c, SV_RHO * SV_AREA * c, SV_AREA, ratio * SV_RHO * SV_AREA * SV_LEN, SV_V0};
    return r;
}

static double rod_mass(const sv_rod *r)
{
    return r->Z / r->c * r->L;
}

static sv_solution *solve_ok(const sv_rod *r)
{
    sv_solution *s = sv_solve(r);
    cr_assert_not_null(s, "sv_solve failed for M = %g", r->M);
    return s;
}

Test(sv_oracle, history_closed_form)
{
    const double ratios[] = {0.05, 0.5, 1.0, 1.2, 1.44, 1.45, 2.0, 5.0, 20.0};
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        sv_solution *s = solve_ok(&r);
        double tau = r.L / r.c, T = r.M / r.Z, tc = sv_sol_contact_time(s);
        double s0 = SV_RHO * r.c * r.v0; /* rho c v0 */
        for (int k = 1; k < 200; k++) {
            double t = 2 * tau * k / 200.0;
            cr_assert(fabs(sv_sol_wall_force(s, t) / r.A - s0) < 1e-12 * s0, "t %g", t);
        }
        /* just after 2L/c: the jump to 3 rho c v0 */
        cr_assert(fabs(sv_sol_wall_force(s, 2 * tau * (1 + 1e-15)) / r.A - 3 * s0) < 1e-12 * s0);
        double end = fmin(4 * tau, tc);
        for (int k = 1; k < 200; k++) {
            double t = 2 * tau + (end - 2 * tau) * k / 200.0, sl = t - 2 * tau;
            double want = s0 * (4 * exp(-sl / T) - 1);
            cr_assert(fabs(sv_wall_stress(&r, t) - want) < 1e-11 * s0,
                      "ratio %g t %g: %.15g vs %.15g", ratios[i], t, sv_wall_stress(&r, t), want);
        }
        /* compressive throughout the contact, zero outside */
        for (int k = 1; k < 2000; k++)
            cr_assert(sv_sol_wall_force(s, tc * k / 2000.0) > 0, "ratio %g", ratios[i]);
        cr_assert_eq(sv_sol_wall_force(s, tc), 0.0);
        cr_assert_eq(sv_sol_wall_force(s, 1.5 * tc), 0.0);
        cr_assert_eq(sv_sol_wall_force(s, -1e-9), 0.0);
        sv_free(s);
    }
}

Test(sv_oracle, first_separation_below_1443)
{
    cr_assert(fabs(2 / log(4.0) - 1.4427) < 1e-4);
    const double ratios[] = {1e-3, 0.01, 0.1, 0.5, 1.0, 1.3, 1.44, 1.4426};
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        double tau = r.L / r.c, EA = SV_E * r.A;
        double want = 2 * tau + r.M * r.c / EA * log(4.0);
        double tc = sv_contact_time(&r);
        cr_assert(fabs(tc - want) < 1e-12 * want, "ratio %g: %.17g vs %.17g", ratios[i], tc, want);
    }
    /* beyond 2/ln 4 the first decay does not reach zero before 4L/c */
    sv_rod r = steel(1.4428);
    cr_assert(sv_contact_time(&r) > 4 * r.L / r.c);
}

Test(sv_oracle, free_rod)
{
    sv_rod r = steel(0.0);
    sv_solution *s = solve_ok(&r);
    double tau = r.L / r.c, m = rod_mass(&r);
    cr_assert(fabs(sv_sol_contact_time(s) - 2 * tau) < 1e-15 * tau);
    cr_assert(fabs(sv_sol_mass_velocity(s) - r.v0) < 1e-14 * r.v0);
    cr_assert(fabs(sv_sol_cm_velocity(s) - r.v0) < 1e-13 * r.v0);
    cr_assert(fabs(sv_sol_impulse(s) - 2 * m * r.v0) < 1e-13 * m * r.v0);
    cr_assert(fabs(sv_sol_energy(s) - 0.5 * m * r.v0 * r.v0) < 1e-13 * m * r.v0 * r.v0);
    sv_free(s);
}

Test(sv_oracle, momentum_and_energy)
{
    const double ratios[] = {0.01, 0.5, 1.0, 1.443, 2.0, 5.0, 10.0, 20.0, 50.0};
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        sv_solution *s = solve_ok(&r);
        double mt = r.M + rod_mass(&r), p0 = -mt * r.v0, e0 = 0.5 * mt * r.v0 * r.v0;
        double dp = sv_sol_momentum(s) - p0, imp = sv_sol_impulse(s);
        cr_assert(fabs(dp - imp) < 1e-12 * mt * r.v0, "ratio %g: impulse %.15g, dP %.15g",
                  ratios[i], imp, dp);
        cr_assert(fabs(sv_sol_energy(s) - e0) < 1e-12 * e0, "ratio %g: E %.15g vs %.15g", ratios[i],
                  sv_sol_energy(s), e0);
        /* rebound: the mass centre leaves the wall, no faster than it came */
        double vcm = sv_sol_cm_velocity(s);
        cr_assert(vcm > 0 && vcm <= r.v0 * (1 + 1e-12), "ratio %g: v_cm %g", ratios[i], vcm);
        sv_free(s);
    }
}

/* After the first separation the free near end moves at -b_in/Z.  Below
 * M/(rho A L) = 2/ln 4, until 4L/c, b_in = rho A c v0 (4 e^{-s/T} - 1), so
 * the gap is v0 (s - s_c - T + 4 T e^{-s/T}), s = t - 2L/c, s_c = T ln 4;
 * at 4L/c the impact front comes back (b_in jumps by 2 Z v0) and can drive
 * the end back onto the wall: a second contact. */
Test(sv_oracle, after_separation)
{
    const double ratios[] = {0.0, 0.1, 0.5, 1.0, 1.3, 1.443, 2.0, 5.0, 10.0, 20.0};
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        sv_solution *s = solve_ok(&r);
        double tc = sv_sol_contact_time(s), tau = r.L / r.c, T = r.M / r.Z;
        if (ratios[i] > 0 && ratios[i] < 1.44) {
            for (int k = 1; k <= 50; k++) {
                double t = tc + (4 * tau - tc) * k / 50.0, sl = t - 2 * tau;
                double want = r.v0 * (sl - T * log(4.0) - T + 4 * T * exp(-sl / T));
                cr_assert(fabs(sv_sol_end_gap(s, t) - want) < 1e-12 * r.v0 * tau,
                          "ratio %g: gap %.15g vs %.15g", ratios[i], sv_sol_end_gap(s, t), want);
            }
        }
        double tr = sv_sol_recontact_time(s);
        if (tr < 0) {
            for (int k = 1; k <= 100; k++)
                cr_assert(sv_sol_end_gap(s, tc + 2 * tau * k / 100.0) > 0, "ratio %g", ratios[i]);
        } else {
            cr_assert(tr > tc && tr <= tc + 2 * tau * (1 + 1e-12));
            cr_assert(fabs(sv_sol_end_gap(s, tr)) < 1e-12 * r.v0 * tau);
            for (int k = 1; k < 100; k++)
                cr_assert(sv_sol_end_gap(s, tc + (tr - tc) * k / 100.0) > 0, "ratio %g", ratios[i]);
        }
        cr_log_info("sv_oracle: ratio %g: first separation %.15f L/c, %s %.15f L/c", ratios[i],
                    tc / tau, tr < 0 ? "clear of the wall until" : "back on the wall at",
                    (tr < 0 ? tc + 2 * tau : tr) / tau);
        sv_free(s);
    }
}

/* An independent march: the rod in N cells, the invariants shifted one cell
 * per step dt = tau/N (exact transport); over a step the cell leaving at
 * the mass is its constant a_in (midpoint rule) and the mass ODE is advanced
 * exactly for it; the wall reflects the leaving b cell.  First separation
 * where the wall force, linear between step midpoints, turns <= 0.  Second
 * order in dt. */
static double march_contact_time(const sv_rod *r, int N)
{
    double tau = r->L / r->c, dt = tau / N, Z = r->Z, T = r->M / r->Z;
    double *a = malloc((size_t)N * sizeof *a), *b = malloc((size_t)N * sizeof *b);
    cr_assert(a && b);
    for (int i = 0; i < N; i++) {
        a[i] = -Z * r->v0;
        b[i] = Z * r->v0;
    }
    double u = -r->v0, fprev = Z * r->v0, tc = -1;
    for (int n = 0; n < 400 * N && tc < 0; n++) {
        double ain = a[N - 1], f = b[0];
        double e = exp(-0.5 * dt / T), umid = ain / Z + (u - ain / Z) * e;
        u = ain / Z + (umid - ain / Z) * e;
        for (int i = N - 1; i > 0; i--)
            a[i] = a[i - 1];
        for (int i = 0; i < N - 1; i++)
            b[i] = b[i + 1];
        b[N - 1] = ain - 2 * Z * umid;
        a[0] = f; /* wall in contact: F = b_in, a_out = b_in */
        double tmid = (n + 0.5) * dt;
        if (tmid > 2 * tau + dt && f <= 0)
            tc = tmid - dt * f / (f - fprev);
        fprev = f;
    }
    free(a);
    free(b);
    return tc;
}

Test(sv_oracle, independent_march)
{
    const double ratios[] = {0.5, 2.0, 5.0, 20.0};
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        double tc = sv_contact_time(&r), tau = r.L / r.c;
        double e1 = fabs(march_contact_time(&r, 400) - tc),
               e2 = fabs(march_contact_time(&r, 800) - tc);
        cr_log_info("sv_oracle march ratio %g: |dtc|/tau %.3e (N=400), %.3e (N=800)", ratios[i],
                    e1 / tau, e2 / tau);
        cr_assert(e2 < 1e-5 * tau && e2 < 0.4 * e1, "ratio %g: march %.3e tau off", ratios[i],
                  e2 / tau);
    }
}

/* The same march with the unilateral wall: a free end reflects -b_in and
 * moves at -b_in/Z; it strikes again where its gap closes.  Contact
 * switches at whole steps, so first order in dt.  Returns the number of
 * contacts, their [on, off) in on/off. */
static int march_contacts(const sv_rod *r, int N, double horizon, double *on, double *off, int max)
{
    double tau = r->L / r->c, dt = tau / N, Z = r->Z, T = r->M / r->Z;
    double *a = malloc((size_t)N * sizeof *a), *b = malloc((size_t)N * sizeof *b);
    cr_assert(a && b);
    for (int i = 0; i < N; i++) {
        a[i] = -Z * r->v0;
        b[i] = Z * r->v0;
    }
    double u = -r->v0, fprev = Z * r->v0, gap = 0, last = 0;
    int contact = 1, nc = 1;
    on[0] = 0;
    for (int n = 0; n < 2000 * N; n++) {
        double tmid = (n + 0.5) * dt;
        if (!contact && tmid > last + horizon)
            break;
        double ain = a[N - 1], f = b[0];
        double e = T > 0 ? exp(-0.5 * dt / T) : 0, umid = ain / Z + (u - ain / Z) * e;
        u = ain / Z + (umid - ain / Z) * e;
        for (int i = N - 1; i > 0; i--)
            a[i] = a[i - 1];
        for (int i = 0; i < N - 1; i++)
            b[i] = b[i + 1];
        b[N - 1] = ain - 2 * Z * umid;
        if (contact && f <= 0) {
            off[nc - 1] = last = tmid - dt * f / (f - fprev);
            contact = 0;
            gap = 0;
        } else if (!contact) {
            double g = gap - f / Z * dt;
            if (g <= 0 && f > 0 && nc < max) {
                on[nc++] = n * dt + dt * gap / (gap - g);
                contact = 1;
            } else
                gap = g;
        }
        a[0] = contact ? f : -f;
        fprev = f;
    }
    free(a);
    free(b);
    return nc;
}

Test(sv_oracle, full_history)
{
    const double ratios[] = {0.0, 0.1, 0.5, 1.0, 1.3, 1.443, 2.0, 5.0, 10.0, 20.0};
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        sv_solution *s = solve_ok(&r);
        sv_full *f = sv_solve_full(&r, 0);
        cr_assert_not_null(f, "ratio %g", ratios[i]);
        double tau = r.L / r.c, on[SV_MAX_CONTACTS], off[SV_MAX_CONTACTS];
        int n = sv_full_contacts(f, on, off, SV_MAX_CONTACTS);
        cr_assert(n >= 1 && on[0] == 0);
        /* the first contact is sv_solve's */
        double tc = sv_sol_contact_time(s), tr = sv_sol_recontact_time(s);
        cr_assert(fabs(off[0] - tc) < 1e-13 * tc, "ratio %g", ratios[i]);
        for (int k = 0; k < 400; k++) {
            double t = tc * (k + 0.5) / 400;
            cr_assert(fabs(sv_full_wall_force(f, t) - sv_sol_wall_force(s, t)) <
                      1e-12 * r.Z * r.v0);
        }
        cr_assert_eq(n > 1, tr > 0, "ratio %g: %d contacts, re-contact %g", ratios[i], n, tr);
        if (n > 1)
            cr_assert(fabs(on[1] - tr) < 1e-12 * tr, "ratio %g", ratios[i]);
        /* compressive inside each contact, zero between */
        for (int c = 0; c < n; c++) {
            for (int k = 0; k < 200; k++) {
                double t = on[c] + (off[c] - on[c]) * (k + 0.5) / 200;
                cr_assert(sv_full_wall_force(f, t) > 0, "ratio %g contact %d", ratios[i], c);
                if (c + 1 < n) {
                    double t2 = off[c] + (on[c + 1] - off[c]) * (k + 0.5) / 200;
                    cr_assert_eq(sv_full_wall_force(f, t2), 0.0);
                }
            }
        }
        /* conservation at the last separation */
        double mt = r.M + rod_mass(&r), p0 = -mt * r.v0, e0 = 0.5 * mt * r.v0 * r.v0;
        cr_assert(fabs(sv_full_momentum(f) - p0 - sv_full_impulse(f)) < 1e-12 * mt * r.v0,
                  "ratio %g", ratios[i]);
        cr_assert(fabs(sv_full_energy(f) - e0) < 1e-12 * e0, "ratio %g", ratios[i]);
        cr_assert(fabs(sv_full_end_time(f) - off[n - 1]) < 1e-15 * off[n - 1]);
        /* a longer watch finds no further contact */
        sv_full *g = sv_solve_full(&r, 120 * tau);
        cr_assert_not_null(g);
        double on2[SV_MAX_CONTACTS], off2[SV_MAX_CONTACTS];
        cr_assert_eq(sv_full_contacts(g, on2, off2, SV_MAX_CONTACTS), n, "ratio %g", ratios[i]);
        sv_full_free(g);
        /* the independent march, first order: within a few steps */
        double mon[SV_MAX_CONTACTS], moff[SV_MAX_CONTACTS];
        int N = 1600, mn = march_contacts(&r, N, 40 * tau, mon, moff, SV_MAX_CONTACTS);
        cr_assert_eq(mn, n, "ratio %g: march %d contacts, exact %d", ratios[i], mn, n);
        for (int c = 0; c < n; c++)
            cr_assert(fabs(mon[c] - on[c]) < 4 * tau / N && fabs(moff[c] - off[c]) < 4 * tau / N,
                      "ratio %g contact %d: march [%.6f, %.6f) exact [%.6f, %.6f)", ratios[i], c,
                      mon[c] / tau, moff[c] / tau, on[c] / tau, off[c] / tau);
        sv_full_free(f);
        sv_free(s);
    }
}

Test(sv_oracle, contact_time_table)
{
    const double ratios[] = {0.0, 0.5, 1.0, 1.443, 2.0, 5.0, 10.0, 20.0};
    cr_log_info("sv_oracle: steel rod L %g m, E %g Pa, rho %g kg/m^3, A %g m^2, v0 %g m/s", SV_LEN,
                SV_E, SV_RHO, SV_AREA, SV_V0);
    cr_log_info("sv_oracle: first contact: M/(rho A L), t_c/(L/c), t_c [s], v_mass/v0, v_cm/v0");
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        sv_solution *s = solve_ok(&r);
        double tau = r.L / r.c, tc = sv_sol_contact_time(s);
        cr_log_info("sv_oracle: %8g %20.15f %20.13e %10.6f %9.6f", ratios[i], tc / tau, tc,
                    sv_sol_mass_velocity(s) / r.v0, sv_sol_cm_velocity(s) / r.v0);
        sv_free(s);
    }
    cr_log_info("sv_oracle: all contacts [on, off)/(L/c); after the last: v_mass/v0, v_cm/v0");
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        sv_rod r = steel(ratios[i]);
        sv_full *f = sv_solve_full(&r, 0);
        cr_assert_not_null(f);
        double tau = r.L / r.c, on[SV_MAX_CONTACTS], off[SV_MAX_CONTACTS];
        int n = sv_full_contacts(f, on, off, SV_MAX_CONTACTS);
        for (int c = 0; c < n; c++)
            cr_log_info("sv_oracle: %8g  contact %d  [%.15f, %.15f)", ratios[i], c + 1, on[c] / tau,
                        off[c] / tau);
        cr_log_info("sv_oracle: %8g  v_mass/v0 %.9f  v_cm/v0 %.9f", ratios[i],
                    sv_full_mass_velocity(f) / r.v0, sv_full_cm_velocity(f) / r.v0);
        sv_full_free(f);
    }
}

Test(sv_oracle, invalid)
{
    sv_rod r = steel(1.0);
    r.v0 = 0;
    cr_assert_null(sv_solve(&r));
    cr_assert(isnan(sv_contact_time(&r)));
    r = steel(1.0);
    r.M = -1;
    cr_assert_null(sv_solve(&r));
    r = steel(1.0);
    r.c = NAN;
    cr_assert(isnan(sv_wall_stress(&r, 0.0)));
    cr_assert_null(sv_solve(NULL));
    cr_assert_null(sv_solve_full(&r, 0));
}
