/* fe_int.h - internal to the finite element model (fe_solve.h): the mesh,
 * the units, the run guards and the contact watch, and the functions the
 * fe_*.c files share.  Units inside: l = E = rho = A = 1.  No global
 * state, no I/O. */
#ifndef FE_INT_H
#define FE_INT_H

#include "ci_internal.h"
#include "fe_beam.h"
#include "fe_solve.h"

/* The mesh: nn = ne + 1 nodes along the column, ne = N n elements, n per
 * bay.  The arrays are views into one block (fe_mesh_alloc), owned by the
 * caller of fe_mesh_alloc. */
typedef struct {
    int nn, ne, n;
    double *x, *y, *ph, *vx, *vy, *vph, *fx, *fy, *fm, *mx, *J;
    unsigned char *fixy;
    fe_beam *el;
    double sumN, Ua, Ub, dtc; /* from the last force evaluation */
    double tmax;              /* largest |end rotation against the chord| there, rad */
    int nc;                   /* joints held on the moving chord (oblique impact, N > 1) */
    double *grad0;            /* nc > 0: 4 per constraint, its gradient at the step's start */
} fe_mesh;

/* Where the mesh stops describing the column.  An element whose ends turn
 * more than FE_ROT_LIMIT against its chord is outside the small-strain
 * element's range (the mesh is too coarse for the deformation: results from
 * then on are not mesh-converged).  A column whose ends have come within
 * FE_FOLD_LIMIT of its length has folded: the model has no self-contact, and
 * with a heavy mass it would let the mass pass through the column and the
 * wall, so the run stops there. */
#define FE_ROT_LIMIT  0.5
#define FE_ROT_STOP   1.0 /* the run stops here: the element is far outside its range */
#define FE_FOLD_LIMIT 0.5
/* Energy balance (kinetic + strain + dissipated against the impact energy)
   beyond which the run counts as diverged. */
#define FE_DIVERGED   1.25
#define FE_DRIFT_WARN 0.01 /* a balance error worth a warning */

typedef struct {
    double tau_rot, tmax;   /* first tau over FE_ROT_LIMIT (0 = never), largest seen */
    double tau_fold;        /* tau where the run stopped folded (0 = did not) */
    double tau_stop;        /* tau where it stopped for rotations over FE_ROT_STOP */
    double tau_div;         /* tau where the late response diverged (after C_R) */
    double drift, drift_cr; /* energy balance error over the run, and up to the C_R moment */
} fe_guard;

typedef struct {
    double eps, v0, r, ma, tscale; /* tau = tscale t */
    double ca, sa;                 /* cos and sin of the impact angle alpha */
    double xL0;                    /* reference x of the mass node, l cos alpha */
} fe_units;

/* The contact bookkeeping both scenes share: a separation counts (C_R,
 * contact end) only once it has lasted an axial round trip t_round = 2l/c;
 * a shorter one is merged into the contact and counted in micro. */
typedef struct {
    int contact, pending;
    long micro;
    double micro_max; /* longest merged separation before the C_R moment, in 2l/c */
    double t_cr_lift; /* start of the separation that gave C_R (-1 before it) */
    double cr_sep;    /* how long that one lasted before the end came back, in 2l/c (0: never) */
    ci_point lift;    /* state at the pending (or last confirmed) lift-off */
    double t_lift;
    ci_energy lift_en; /* energies there: the caller fills them when a lift-off starts */
} fe_watch;

/* fe_mesh.c */
void fe_mesh_forces(fe_mesh *me);
void fe_mesh_warn(ci_result *res, int n, int geometric);
double fe_mesh_kinetic(const fe_mesh *me);
void fe_mesh_point(const fe_mesh *me, const fe_units *un, double t, double R, int contact,
                   ci_point *pt);
void fe_mesh_energy(const fe_mesh *me, const fe_units *un, double tau, ci_energy *en);
char *fe_mesh_alloc(fe_mesh *me, int N, int n, int nc);
void fe_mesh_elements(fe_mesh *me, double I, const ci_options *o);

/* fe_chord.c */
void fe_chord_save(fe_mesh *me);
void fe_chord_positions(fe_mesh *me, double dt, int fix_w);
double fe_chord_velocities(fe_mesh *me, int fix_w, double tol);

/* fe_run.c */
int fe_run_guard_step(fe_guard *g, const fe_mesh *me, double tau, double span, double span0);
int fe_run_guard_energy(fe_guard *g, const ci_rec *rec, double E, double E0, double tau);
int fe_run_watch_step(fe_watch *w, ci_rec *rec, ci_result *res, const ci_point *prev,
                      const ci_point *pt, double t, double dt, double t_round, int now,
                      int *confirmed);
ci_status fe_run_begin(const fe_mesh *me, const fe_units *un, const ci_params *p,
                       const ci_options *o, double tau_min_end, ci_rec *rec, ci_result *res,
                       double *dt_fixed, ci_error *err);
ci_status fe_run_step_size(const fe_mesh *me, const fe_units *un, const ci_options *o,
                           double dt_fixed, long steps, double tau, double *dt, double *hmax,
                           ci_error *err);
ci_status fe_run_end(const fe_mesh *me, const fe_units *un, const ci_options *o, const fe_guard *g,
                     int divergent, double dt_fixed, double hmax, long steps, ci_rec *rec,
                     const ci_point *pt, ci_result *res, ci_error *err);
int fe_run_past_cap(ci_result *res, double tau, double cap, double tau_min_end);
void fe_run_watch_warn(const fe_watch *w, ci_result *res, const char *what);

/* fe_scene_wall.c */
ci_status fe_wall_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                        ci_error *err, int n);

/* fe_scene_drop.c */
ci_status fe_drop_solve(const ci_params *p, const ci_options *o, double tau_min_end, ci_result *res,
                        ci_error *err, int n);

#endif
