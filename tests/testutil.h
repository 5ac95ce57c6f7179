/* testutil.h - small helpers shared by the Criterion tests. */
#ifndef TESTUTIL_H
#define TESTUTIL_H

#include "colimpact.h"

#include <gsl/gsl_errno.h>

#define CI_PI_T 3.14159265358979323846

/* Solve with the given model/integrator; Criterion-asserts success. */
ci_result tu_solve(ci_model model, ci_params p, ci_integrator integ, double step, double tol,
                   int history);
/* The converged reference C_R etc.: adaptive at tolerance 1e-12. */
ci_result tu_reference(ci_params p);
/* Observed order from errors at steps h and h/2. */
double tu_order(double err_h, double err_h2);
/* Criterion suite init: GSL must report errors, not abort. */
void tu_setup(void);

#endif
