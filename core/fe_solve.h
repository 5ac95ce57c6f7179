/* fe_solve.h - the nonlinear finite element model of the scene (docs/model.md
 * the finite element model): explicit central differences on a corotational beam mesh.
 * Internal to core/. */
#ifndef FE_SOLVE_H
#define FE_SOLVE_H

#include "core_int.h"

#define FE_ELEMENTS_DEFAULT 8 /* elements per bay */
#define FE_ELEMENTS_MIN     2
#define FE_ELEMENTS_MAX     256
#define FE_SAFETY           0.9 /* dt = FE_SAFETY * critical step */

/* Solve the scene with N bays of o->fe_elements elements each.
 *
 * Inputs are nondimensional (p: m, v, e_bar, alpha_bar, N and the required
 * eps_E > 0, else CI_EINVAL naming params.eps_E).  Internally the model is
 * dimensional with l = E = rho = A = 1 (so c = 1, m_c = 1), r =
 * sqrt(eps_E)/(N pi), I = r^2, tan(alpha) = alpha_bar/sqrt(eps_E),
 * m_a = m cos^2(alpha)/((N pi)^2 eps_E), v0 = v N pi eps_E^1.5/cos(alpha),
 * imperfection e_bar r; the column is tilted by alpha in the xy plane, the
 * wall normal is x, both ends move along x only (for alpha != 0 and N > 1
 * the joints are held on the turning end-to-end chord by an ideal
 * constraint, RATTLE); every result is reported through the
 * recorder in the nondimensional units of docs/model.md (tau, u_bar of the mass node,
 * f = mid-bay deflection of the first bay (at the wall) from its chord over
 * r, P = mean element axial force / P_E, P1 = -(wall normal force) / P_E).
 * res->energy_drift is the energy balance error (kinetic + axial and bending
 * strain + wall dissipation against the impact energy) over the run,
 * res->damping_work the wall dissipation (units of E A l eps_E^2).
 *
 * Options used: fe_elements (0 = FE_ELEMENTS_DEFAULT), fe_geometric, fe_scene, step
 * (fixed dtau; refused with CI_EUNSTABLE above the critical step unless
 * allow_unstable), max_steps (CI_ELIMIT), history, tau_end, cr_only.
 * tau_min_end: integrate at least to here.
 *
 * Scene (o->fe_scene): 0 the paper's scene above (the default).  1 and 2
 * the drop test (docs/model.md, the finite element model, last bullet): a rigid mass m_a
 * moving at v0 along the column axis strikes the top end (node N n) of the
 * initially resting, stress-free column of the same N bays, imperfection and
 * elements, whose base (node 0) is fixed in x and y, with its rotation free
 * (1, pinned) or held (2, clamped).  The top node is guided along the axis
 * (y held, x and rotation free); the bay joints keep y = 0 as above.  The
 * mass is a separate rigid body with a kinematic unilateral contact on the
 * top node (no penetration; it can separate and re-contact): an arrival is a
 * perfectly inelastic collision of the mass with the top node's lumped mass
 * (momentum kept, the kinetic energy lost booked as contact dissipation);
 * in contact they move as one body and part as soon as the column stops
 * pushing the top up.  No gravity.  alpha_bar must be 0 (else CI_ENOTIMPL
 * naming params.alpha).  Same units and nondimensional parameters (m, v
 * through m_a and v0 as above, cos(alpha) = 1); the reported fields mean:
 * tau = t v0/eps_E from the first touch; u_bar = displacement of the mass
 * (toward the base negative) / (l eps_E); u_bar' = mass velocity / v0
 * (-1 at impact); C_R = u_bar' at the first sustained separation of the
 * mass from the column top (apart for longer than 2 l/c; shorter ones are
 * merged into the contact, as for the wall); P1 = -(contact force on the
 * top, compression positive) / P_E, so compression is negative as in the
 * paper's scene; P = mean element axial force / P_E; f = mid-bay deflection
 * of the first bay (at the base) from its chord over r; contact intervals
 * are those of the mass on the top; energy_drift is the balance of kinetic
 * (mass and column) + strain energy + contact dissipation against
 * m_a v0^2 / 2 (energy_initial: T_m only); damping_work the contact
 * dissipation.  The run stops once the mass, apart for longer than 2 l/c,
 * moves up faster than the top node and is more than eps_E l above it, or
 * at the usual cap (with a warning).  P_E is the pinned-pinned Euler load
 * of the bay in both cases (the clamped-pinned one is about 2.05 P_E for
 * N = 1).
 *
 * Memory: one block of about 12 doubles per node plus one fe_beam per
 * element (N * fe_elements elements, at most CI_N_MAX * FE_ELEMENTS_MAX),
 * freed before return; the history (if any) is owned by res as for every
 * model.  On failure res holds no allocation.  No global state, no I/O. */
ci_status fe_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                   ci_error *err);

#endif
