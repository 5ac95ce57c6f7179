/* fe_solve.h - the nonlinear finite element model of the scene (model spec
 * Section 7): explicit central differences on a corotational beam mesh.
 * Internal to core/. */
#ifndef FE_SOLVE_H
#define FE_SOLVE_H

#include "ci_internal.h"

#define FE_ELEMENTS_DEFAULT 8 /* elements per bay */
#define FE_ELEMENTS_MIN     2
#define FE_ELEMENTS_MAX     256
#define FE_SAFETY           0.9 /* dt = FE_SAFETY * critical step */

/* Solve the scene with N bays of o->fe_elements elements each.
 *
 * Inputs are nondimensional (p: m, v, e_bar, alpha_bar, N and the required
 * eps_E > 0, else CI_EINVAL naming params.eps_E; alpha_bar != 0 needs N = 1,
 * else CI_ENOTIMPL naming params.alpha).  Internally the model is
 * dimensional with l = E = rho = A = 1 (so c = 1, m_c = 1), r =
 * sqrt(eps_E)/(N pi), I = r^2, tan(alpha) = alpha_bar/sqrt(eps_E),
 * m_a = m cos^2(alpha)/((N pi)^2 eps_E), v0 = v N pi eps_E^1.5/cos(alpha),
 * imperfection e_bar r; the column is tilted by alpha in the xy plane, the
 * wall normal is x, both ends move along x only; every result is reported through the
 * recorder in the spec's nondimensional units (tau, u_bar of the mass node,
 * f = mid-bay deflection of the first bay (at the wall) from its chord over
 * r, P = mean element axial force / P_E, P1 = -(wall normal force) / P_E).
 * res->energy_drift is the energy balance error (kinetic + axial and bending
 * strain + wall dissipation against the impact energy) over the run,
 * res->damping_work the wall dissipation (units of E A l eps_E^2).
 *
 * Options used: fe_elements (0 = FE_ELEMENTS_DEFAULT), fe_geometric, step
 * (fixed dtau; refused with CI_EUNSTABLE above the critical step unless
 * allow_unstable), max_steps (CI_ELIMIT), history, tau_end, cr_only.
 * tau_min_end: integrate at least to here.
 *
 * Memory: one block of about 12 doubles per node plus one fe_beam per
 * element (N * fe_elements elements, at most CI_N_MAX * FE_ELEMENTS_MAX),
 * freed before return; the history (if any) is owned by res as for every
 * model.  On failure res holds no allocation.  No global state, no I/O. */
ci_status fe_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                   ci_error *err);

#endif
