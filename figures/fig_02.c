/* fig_02.c - Fig. 2: the linear impact response (placeholder, to be drawn). */
#include "fig.h"

#include "plot.h"

int fig_02(fig_book *b, strbuf *svg)
{
    ci_params p = fig_params(4.0, 1.0, 0.0, 0.0, 0.0);
    ci_result r;
    if (fig_solve(CI_MODEL_LINEAR, &p, 400, 0.0, 0, &r) != CI_OK)
        return -1;
    plot_begin(svg, 400, 100, "Fig. 2");
    plot_end(svg);
    fig_state(b, "Fig. 2", "C_R = 1 for the linear solution", "1", r.cr_raw > 0.999, "%.4f",
              r.cr_raw);
    ci_result_free(&r);
    return 0;
}
