/* fig_12.c - stub: not drawn yet. */
#include "fig.h"

int fig_12(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig12", "not drawn yet", "-", 0, "-");
    return -1;
}
