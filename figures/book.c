/* book.c - the statement book of the figures (figures.h). */
#include "figures.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void copy(char *dst, size_t cap, const char *src)
{
    snprintf(dst, cap, "%s", src ? src : "");
}

/* A new statement at the end of the book, or NULL when out of memory. */
static fig_statement *book(fig_book *b, const char *fig, const char *said, const char *paper)
{
    if (b->n == b->cap) {
        int cap = b->cap ? 2 * b->cap : 64;
        fig_statement *s = realloc(b->s, (size_t)cap * sizeof *s);
        if (!s)
            return NULL;
        b->s = s;
        b->cap = cap;
    }
    fig_statement *st = &b->s[b->n++];
    memset(st, 0, sizeof *st);
    copy(st->fig, sizeof st->fig, fig);
    copy(st->said, sizeof st->said, said);
    copy(st->paper, sizeof st->paper, paper);
    return st;
}

int fig_state(fig_book *b, const char *fig, const char *said, const char *paper, int holds,
              const char *fmt, ...)
{
    fig_statement *st = book(b, fig, said, paper);
    if (!st)
        return 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->computed, sizeof st->computed, fmt, ap);
    va_end(ap);
    st->holds = holds;
    return holds;
}

void fig_differs(fig_book *b, const char *fig, const char *said, const char *paper, int holds,
                 const char *why, const char *fmt, ...)
{
    fig_statement *st = book(b, fig, said, paper);
    if (!st)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->computed, sizeof st->computed, fmt, ap);
    va_end(ap);
    st->holds = holds;
    if (!holds)
        copy(st->differs, sizeof st->differs, why);
}

ci_params fig_params(double m, double v, double e, double alpha, double eps_E)
{
    ci_params p;
    memset(&p, 0, sizeof p);
    p.N = 1;
    p.m = m;
    p.v = v;
    p.e = e;
    p.alpha = alpha;
    p.eps_E = eps_E;
    return p;
}

void fig_options(ci_options *o, int n_hist, double tau_end, int fe_elements)
{
    ci_options_default(o);
    o->history = n_hist;
    o->tau_end = tau_end;
    o->fe_elements = fe_elements;
}

ci_status fig_solve(ci_model model, const ci_params *p, int n_hist, double tau_end, int fe_elements,
                    ci_result *res)
{
    ci_options o;
    fig_options(&o, n_hist, tau_end, fe_elements);
    memset(res, 0, sizeof *res);
    return ci_solve(model, p, &o, res, NULL);
}
