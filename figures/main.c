/*
 * main.c - build/paper_figures: regenerates the paper's figures.
 *
 *   paper_figures [--out DIR] [--check] [--only NAME[,NAME...]]
 *
 * Computes each figure of figures/list.c, writes DIR/<name>.svg and the
 * statement table DIR/README.md (DIR default docs/figures), and prints the
 * statements.  --check: exits 1 when a statement does not hold (make test;
 * those booked with fig_differs, known and explained, do not count);
 * without --out nothing is written then.  --only: just those figures.
 */
#include "figures.h"

#include <gsl/gsl_errno.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int wanted(const char *only, const char *name)
{
    if (!only)
        return 1;
    size_t n = strlen(name);
    for (const char *p = only; (p = strstr(p, name)) != NULL; p += n)
        if ((p == only || p[-1] == ',') && (p[n] == '\0' || p[n] == ','))
            return 1;
    return 0;
}

static int write_file(const char *dir, const char *name, const char *ext, const char *text)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s%s", dir, name, ext);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "paper_figures: cannot write %s\n", path);
        return -1;
    }
    int bad = fputs(text, f) < 0;
    bad |= fclose(f) != 0;
    if (bad)
        fprintf(stderr, "paper_figures: error writing %s\n", path);
    return bad ? -1 : 0;
}

/* Markdown cell text: '|' would end the cell. */
static void cell(strbuf *b, const char *s)
{
    for (; *s; s++)
        if (*s == '|')
            sb_puts(b, "\\|");
        else
            sb_putc(b, *s);
}

static char *statement_table(const fig_book *bk, const char *only)
{
    strbuf b = STRBUF_INIT;
    sb_puts(&b,
            "# The paper's figures, regenerated\n\n"
            "Written by `make figures` (`build/paper_figures --out docs/figures`); do not edit by "
            "hand.\nEach figure is computed by the core library and drawn by the project's "
            "plotting module (server/plot.c).  `make test` checks that every statement below "
            "still holds (tests/integration/test_figures.py), not that the pictures are "
            "unchanged.  The physics and the definitions are in [docs/model.md](../model.md).\n\n");
    for (int i = 0; i < fig_count; i++)
        if (wanted(only, fig_list[i].name))
            sb_printf(&b, "- [%s](%s.svg): %s\n", fig_list[i].name, fig_list[i].name,
                      fig_list[i].caption);
    sb_puts(&b, "\n## What the paper says, and what colimpact computes\n\n"
                "| figure | the paper says | paper | colimpact | holds |\n"
                "| --- | --- | --- | --- | --- |\n");
    for (int i = 0; i < bk->n; i++) {
        const fig_statement *s = &bk->s[i];
        sb_printf(&b, "| %s | ", s->fig);
        cell(&b, s->said);
        sb_puts(&b, " | ");
        cell(&b, s->paper);
        sb_puts(&b, " | ");
        cell(&b, s->computed);
        if (s->differs[0]) {
            sb_puts(&b, " | no, known: ");
            cell(&b, s->differs);
            sb_puts(&b, " |\n");
        } else
            sb_printf(&b, " | %s |\n", s->holds ? "yes" : "**no**");
    }
    sb_puts(&b, "\nRegenerate one figure: `build/paper_figures --out docs/figures --only NAME` "
                "(that rewrites this table with its statements only; run the whole set before "
                "committing).\n");
    return sb_finish(&b);
}

int main(int argc, char **argv)
{
    const char *out = NULL, *only = NULL;
    int check = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--out") && i + 1 < argc)
            out = argv[++i];
        else if (!strcmp(argv[i], "--only") && i + 1 < argc)
            only = argv[++i];
        else if (!strcmp(argv[i], "--check"))
            check = 1;
        else {
            fprintf(stderr, "usage: paper_figures [--out DIR] [--check] [--only NAME[,NAME...]]\n");
            return 2;
        }
    }
    gsl_set_error_handler_off(); /* GSL reports errors to the core instead of aborting */
    if (!out && !check)
        out = "docs/figures";
    fig_book bk = {NULL, 0, 0};
    int failed = 0;
    for (int i = 0; i < fig_count; i++) {
        if (!wanted(only, fig_list[i].name))
            continue;
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        strbuf svg = STRBUF_INIT;
        int rc = fig_list[i].make(&bk, &svg);
        char *text = sb_finish(&svg);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        double s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        fprintf(stderr, "%s: %.2f s%s\n", fig_list[i].name, s, rc ? " (a solve FAILED)" : "");
        if (rc != 0 || !text)
            failed = 1;
        else if (out && write_file(out, fig_list[i].name, ".svg", text) != 0)
            failed = 1;
        free(text);
    }
    int broken = 0, known = 0;
    for (int i = 0; i < bk.n; i++) {
        const fig_statement *s = &bk.s[i];
        printf("%-8s %-5s %s | paper: %s | colimpact: %s%s%s\n", s->fig,
               s->differs[0] ? "KNOWN"
               : s->holds    ? "ok"
                             : "NO",
               s->said, s->paper, s->computed, s->differs[0] ? " | why: " : "", s->differs);
        known += s->differs[0] != '\0';
        broken += !s->holds && !s->differs[0];
    }
    printf("%d statements: %d hold, %d known not to (explained), %d do not\n", bk.n,
           bk.n - broken - known, known, broken);
    if (out) {
        char *table = statement_table(&bk, only);
        if (!table || write_file(out, "README", ".md", table) != 0)
            failed = 1;
        free(table);
    }
    free(bk.s);
    return failed || (check && broken) ? 1 : 0;
}
