/* fig_04_07.c - stub: not drawn yet. */
#include "fig.h"

int fig_04(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig04", "not drawn yet", "-", 0, "-");
    return -1;
}

int fig_05(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig05", "not drawn yet", "-", 0, "-");
    return -1;
}

int fig_06(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig06", "not drawn yet", "-", 0, "-");
    return -1;
}

int fig_07(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig07", "not drawn yet", "-", 0, "-");
    return -1;
}
