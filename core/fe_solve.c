/* fe_solve.c - the finite element model's entry (fe_solve.h): the checks
 * both scenes share, then the scene (fe_scene_wall.c, fe_scene_drop.c). */
#include "fe_solve.h"
#include "fe_int.h"

ci_status fe_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                   ci_error *err)
{
    res->h_tau = NULL;
    res->n_hist = 0;
    if (!(p->eps_E > 0.0) || !(p->eps_E < 1.0))
        return err_fail(err, CI_EINVAL, "params.eps_E",
                        "the finite element model needs params.eps_E in (0, 1) (it sets the "
                        "slenderness and the axial wave speed), got %g",
                        p->eps_E);
    const int n = o->fe_elements ? o->fe_elements : FE_ELEMENTS_DEFAULT;
    if (n < FE_ELEMENTS_MIN || n > FE_ELEMENTS_MAX)
        return err_fail(err, CI_EINVAL, "options.fe_elements",
                        "options.fe_elements = %d must be in [%d, %d]", n, FE_ELEMENTS_MIN,
                        FE_ELEMENTS_MAX);
    const fe_law *law = &fe_wall_law;
    if (o->fe_scene == 1 || o->fe_scene == 2) {
        if (p->alpha != 0.0)
            return err_fail(err, CI_ENOTIMPL, "params.alpha",
                            "the finite element drop test (options.fe_scene %d) has an axial "
                            "impact only (params.alpha = 0)",
                            o->fe_scene);
        law = &fe_drop_law;
    }
    fe_run r = {.p = p, .o = o, .tau_min_end = tau_min_end, .res = res, .err = err, .n = n};
    return fe_run_solve(&r, law);
}
