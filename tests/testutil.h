/* testutil.h - small helpers shared by the Criterion tests. */
#ifndef TESTUTIL_H
#define TESTUTIL_H

#include "colimpact/colimpact.h"
#include "fe_beam.h"

#include <gsl/gsl_errno.h>

#define CI_PI_T 3.14159265358979323846

/* Solve with the given model/integrator; Criterion-asserts success. */
ci_result tu_solve(ci_model model, ci_params p, ci_integrator integ, double step, double tol,
                   int history);
/* The converged reference C_R etc.: adaptive at tolerance 1e-12. */
ci_result tu_reference(ci_params p);
/* Observed order from errors at steps h and h/2. */
double tu_order(double err_h, double err_h2);
/* A full solve without history (fe_elements, fe_geometric and accuracy set
   as given, the rest default); Criterion-asserts success. */
ci_result tu_run(ci_model model, ci_params p, int fe_elements, int geometric, double accuracy);
/* 1 when some warning of r contains needle. */
int tu_has_warning(const ci_result *r, const char *needle);
/* 1 when r holds a warning of code c. */
int tu_has_code(const ci_result *r, ci_warning_code c);
/* Criterion suite init: GSL must report errors, not abort. */
void tu_setup(void);

#define TU_FE_NMAX 32 /* elements tu_fe_tangent handles */
/* Tangent stiffness of the transverse dofs (y_1..y_{n-1}, phi_0..phi_n:
 * nd = 2n) of a chain of n elements pinned at both ends, by central
 * differences of step h of fe_beam_force at the nodal state (x, y, ph; y
 * and ph are perturbed and restored).  K is nd x nd, row-major, caller's. */
void tu_fe_tangent(const fe_beam *el, int n, const double *x, double *y, double *ph, double h,
                   double *K);

#endif
