/* fig_03.c - stub: not drawn yet. */
#include "fig.h"

int fig_03(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig03", "not drawn yet", "-", 0, "-");
    return -1;
}
