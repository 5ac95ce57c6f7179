/* fig_08_09.c - stub: not drawn yet. */
#include "fig.h"

int fig_08(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig08", "not drawn yet", "-", 0, "-");
    return -1;
}

int fig_09(fig_book *b, strbuf *svg)
{
    (void)svg;
    fig_state(b, "fig09", "not drawn yet", "-", 0, "-");
    return -1;
}
