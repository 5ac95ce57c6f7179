/* fig_10_11.c - stub: not drawn yet. */
#include "fig.h"

int fig_10(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig10", "not drawn yet", "-", 0, "-");
    return -1;
}

int fig_11(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig11", "not drawn yet", "-", 0, "-");
    return -1;
}
