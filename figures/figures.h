/*
 * figures.h - the paper's figures regenerated (make figures): each figure
 * is one function that computes its curves with the core library, draws
 * them with the project's plotting module (server/plot.h) and books every
 * statement the paper makes about it next to the number colimpact
 * computes.  main.c writes the SVGs and the statement table
 * (docs/figures/README.md) and, with --check, fails when a statement no
 * longer holds.
 */
#ifndef COLIMPACT_FIGURES_H
#define COLIMPACT_FIGURES_H

#include "colimpact/colimpact.h"
#include "strbuf.h"

/* One statement of the paper about a figure, beside what colimpact computes. */
typedef struct {
    char fig[16];       /* "Fig. 4" */
    char said[256];     /* the paper's statement, in its words or close to them */
    char paper[64];     /* the paper's number or claim ("1 rebound", "about 8.3") */
    char computed[128]; /* colimpact's number, with what decides it */
    int holds;          /* 1 when colimpact's number agrees with the statement */
    char differs[256];  /* a statement colimpact does not reproduce, known and explained
                           here (fig_differs); empty otherwise */
} fig_statement;

/* The statements booked so far.  Owned by main.c; figures append through
   fig_state(). */
typedef struct {
    fig_statement *s;
    int n, cap;
} fig_book;

/* Books a statement: fig "Fig. 4", the paper's words said and number paper,
   whether it holds, and colimpact's number as printf text.  Returns holds
   (so that a figure can chain checks); an allocation failure is booked as a
   statement that does not hold. */
#if defined(__GNUC__)
__attribute__((format(printf, 6, 7)))
#endif
int fig_state(fig_book *b, const char *fig, const char *said, const char *paper, int holds,
              const char *fmt, ...);

/* Books a statement that colimpact is known not to reproduce: as
   fig_state when it holds after all; otherwise marked as a known
   difference, with why saying what was measured to explain it (other
   integrators, meshes, nearby parameters).  A known difference stays in
   the table with colimpact's number and does not fail --check. */
#if defined(__GNUC__)
__attribute__((format(printf, 7, 8)))
#endif
void fig_differs(fig_book *b, const char *fig, const char *said, const char *paper, int holds,
                 const char *why, const char *fmt, ...);

/* A figure: name (the file docs/figures/<name>.svg), what it shows, and the
   function that computes it, appends the SVG document to svg and books its
   statements in b.  make() returns 0, or -1 when a solve failed (the
   figure is then incomplete and main fails). */
typedef struct {
    const char *name;
    const char *caption;
    int (*make)(fig_book *b, strbuf *svg);
} fig_entry;

/* The figures, in the paper's order (figures/list.c). */
extern const fig_entry fig_list[];
extern const int fig_count;

/* A solve of the paper's nondimensional scene (e, alpha, m, v; N = 1,
   eps_E as given, 0 for none) with the model's default options and a
   history of n_hist samples (0: none); res is freed by the caller
   (ci_result_free).  Returns ci_solve's status. */
ci_status fig_solve(ci_model model, const ci_params *p, int n_hist, double tau_end, int fe_elements,
                    ci_result *res);

/* The options fig_solve solves with: the defaults, a history of n_hist
   samples, tau_end and fe_elements (0: the defaults). */
void fig_options(ci_options *o, int n_hist, double tau_end, int fe_elements);

/* The paper's scene: N = 1 bay, imperfection e, angle parameter alpha, mass
   m and velocity v, Euler strain eps_E (0: none). */
ci_params fig_params(double m, double v, double e, double alpha, double eps_E);

#endif
