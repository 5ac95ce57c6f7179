/* sv_oracle.h - exact 1-D (Saint-Venant) solution of an elastic rod with a
 * rigid tail mass striking a rigid wall, by the method of characteristics.
 *
 * Rod 0 <= x <= L, wave speed c, impedance Z = rho A c (force/velocity),
 * section A, rigid mass M attached at x = L; the whole moves at v0 toward the
 * wall at x = 0 and its near end strikes it at t = 0.  Unilateral contact:
 * the near end stays on the wall while the wall force is compressive and
 * leaves when that force returns to zero.  sv_solve stops at the first
 * separation (its wall force is zero from then on); sv_solve_full follows
 * re-contacts too (the near end can come back onto the wall, e.g. for
 * M/(rho A L) = 1: the impact front returning at 4L/c drives it back).
 *
 * The network is marched in steps of 2L/c; between arrivals every signal is
 * p + Q(s) exp(-s/T) exactly (s local time, Q a polynomial, T = M/Z), so the
 * result is exact to rounding, with no spatial discretisation.
 *
 * Conventions: force and stress positive in compression; velocities positive
 * away from the wall (the initial velocity is -v0).  Any consistent units. */
#ifndef SV_ORACLE_H
#define SV_ORACLE_H

typedef struct {
    double L, c, Z, A, M, v0;
} sv_rod;

typedef struct sv_solution sv_solution;

/* Solve; NULL if the rod is invalid (L, c, Z, A, v0 > 0, M >= 0 required)
 * or contact lasts more than SV_MAX_PIECES transits 2L/c. */
#define SV_MAX_PIECES 400
sv_solution *sv_solve(const sv_rod *r);
void sv_free(sv_solution *s);

/* Wall force (compression > 0) at time t: 0 for t < 0 and t >= contact time. */
double sv_sol_wall_force(const sv_solution *s, double t);
double sv_sol_contact_time(const sv_solution *s);
/* Velocity of the tail mass at separation (away from the wall > 0). */
double sv_sol_mass_velocity(const sv_solution *s);
/* Velocity of the mass centre after separation: total momentum / (M + rho A L). */
double sv_sol_cm_velocity(const sv_solution *s);
/* Wall impulse int_0^tc F dt; total momentum, kinetic + strain energy at tc
 * (from the field state along the rod and the mass). */
double sv_sol_impulse(const sv_solution *s);
double sv_sol_momentum(const sv_solution *s);
double sv_sol_energy(const sv_solution *s);
/* Displacement of the near end past the wall (>= 0 means clear of it) at a
 * time tc <= t <= tc + 2L/c, with the wall end free after tc. */
double sv_sol_end_gap(const sv_solution *s, double t);
/* First time in (tc, tc + 2L/c] at which the near end, free after tc, comes
 * back to the wall (a second contact, not modelled further), or -1 if it stays
 * clear over that window (beyond it the free end's own reflection matters). */
double sv_sol_recontact_time(const sv_solution *s);

/* Convenience forms (solve each call): wall stress F/A, contact time, mass
 * velocity at separation.  NAN for an invalid rod. */
double sv_wall_stress(const sv_rod *r, double t);
double sv_contact_time(const sv_rod *r);
double sv_rebound_velocity(const sv_rod *r);

/* The whole history with re-contacts: every contact interval [on, off),
 * up to SV_MAX_CONTACTS, followed until the end has been clear of the wall
 * for `horizon` (0: 40 L/c) after the last separation.  NULL on an invalid
 * rod or too many contacts.  Momentum, energy and the tail-mass velocity
 * are those at sv_full_end_time, the last separation. */
#define SV_MAX_CONTACTS 64
typedef struct sv_full sv_full;
sv_full *sv_solve_full(const sv_rod *r, double horizon);
void sv_full_free(sv_full *s);
double sv_full_wall_force(const sv_full *s, double t);
int sv_full_contacts(const sv_full *s, double *on, double *off, int max);
double sv_full_impulse(const sv_full *s);
double sv_full_momentum(const sv_full *s);
double sv_full_energy(const sv_full *s);
double sv_full_end_time(const sv_full *s);
double sv_full_mass_velocity(const sv_full *s);
double sv_full_cm_velocity(const sv_full *s);

#endif
