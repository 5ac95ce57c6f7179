/* fig_14.c - stub: not drawn yet. */
#include "fig.h"

int fig_14(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig14", "not drawn yet", "-", 0, "-");
    return -1;
}
