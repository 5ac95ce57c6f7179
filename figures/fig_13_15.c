/* fig_13_15.c - stub: not drawn yet. */
#include "fig.h"

int fig_13(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig13", "not drawn yet", "-", 0, "-");
    return -1;
}

int fig_15(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig15", "not drawn yet", "-", 0, "-");
    return -1;
}
