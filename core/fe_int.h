/* fe_int.h - internal to the finite element model (fe_solve.h): the mesh,
 * the units, the run guards and the contact watch, and the functions the
 * fe_*.c files share.  Units inside: l = E = rho = A = 1.  No global
 * state, no I/O. */
#ifndef FE_INT_H
#define FE_INT_H

#include "core_int.h"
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
    rec_point lift;   /* state at the pending (or last confirmed) lift-off */
    double t_lift;
    ci_energy lift_en; /* energies there: the scene's lift fills them when a lift-off starts */
} fe_watch;

/* fe_mesh.c */
/* Internal forces, strain energies, axial force sum, critical step and
   largest end rotation at the current nodes (into me). */
void fe_mesh_forces(fe_mesh *me);
/* The warning for a mesh too coarse to buckle right. */
void fe_mesh_warn(ci_result *res, int n, int geometric);
/* Kinetic energy of the nodes (lumped masses mx, inertias J). */
double fe_mesh_kinetic(const fe_mesh *me);
/* The reported point at time t with contact force R (compression
   positive), in the nondimensional units of docs/model.md. */
void fe_mesh_point(const fe_mesh *me, const fe_units *un, double t, double R, int contact,
                   rec_point *pt);
/* The energies at tau in units of E A l eps_E^2 (T_m the mass node's). */
void fe_mesh_energy(const fe_mesh *me, const fe_units *un, double tau, ci_energy *en);
/* One block for the mesh's arrays (the caller frees it), or NULL. */
char *fe_mesh_alloc(fe_mesh *me, int N, int n, int nc);
/* The elements on the reference nodes, second moment I; lumped masses. */
void fe_mesh_elements(fe_mesh *me, double I, const ci_options *o);

/* fe_chord.c: the joints held on the moving chord (RATTLE), wall node's x
   held when fix_w */
void fe_chord_save(fe_mesh *me);
void fe_chord_positions(fe_mesh *me, double dt, int fix_w);
/* returns the constraint impulse on the wall node in x */
double fe_chord_velocities(fe_mesh *me, int fix_w, double tol);

/* A run of either scene: the request it answers, the model and the state of
 * the time integration.  Time t in l/c (tau = t * un.tscale); energies in
 * E A l (l = E = A = 1).  The request's pointers are borrowed; the mesh's
 * block (blk) is the run's own, freed by fe_run_solve. */
typedef struct fe_run {
    /* the request */
    const ci_params *p;
    const ci_options *o;
    double tau_min_end; /* integrate at least to here */
    ci_result *res;
    ci_error *err;
    int n; /* elements per bay */
    /* the model (the scene's setup fills it) */
    fe_mesh me;
    fe_units un;
    char *blk; /* the mesh's one allocation (fe_mesh_alloc) */
    double E0; /* impact energy */
    /* the run */
    rec_state rec;
    fe_guard guard;
    fe_watch w;
    rec_point pt, prev; /* the point just reported and the one before */
    double dt_fixed;    /* the fixed step in time, 0 for the automatic one */
    double hmax;        /* largest step taken */
    double t, cap, t_round;
    double D; /* dissipated at the contact (wall or mass) */
    long steps;
    int divergent; /* fe_run_guard_energy's last answer */
    /* the contact state of the scene */
    double a_end;          /* x acceleration of the struck end node, contact reaction included */
    int held;              /* wall, chord constraints: the wall node held through the step */
    int clamped;           /* drop test: the base's rotation held */
    double xm, vm, am, mt; /* drop test: the mass's face, velocity, acceleration; top node mass */
} fe_run;

/* What makes a scene: its contact law, called by the one driver
 * (fe_run_solve) in this order. */
typedef struct {
    /* units, mesh and masses, impact energy E0, forces evaluated; on failure
       r->blk is NULL */
    ci_status (*setup)(fe_run *r);
    /* the first touch, and the first point r->pt */
    void (*impact)(fe_run *r);
    /* first half-kick, drift and the contact's arrival over dt; returns the
       arrival impulse over dt (a contact force) */
    double (*drift)(fe_run *r, double dt);
    /* after the forces: the contact's reaction (*force, compression
       positive), the second half-kick, the energy balance *E; returns 1 while
       the end is in contact */
    int (*settle)(fe_run *r, double dt, double *force, double *E);
    /* r->pt from the state at r->t, contact force `force` */
    void (*point)(fe_run *r, double force, int now);
    /* the energies at a lift-off starting at r->prev, into r->w.lift_en */
    void (*lift)(fe_run *r);
    /* whether the end, apart for longer than 2l/c, has gone for good */
    int (*apart)(const fe_run *r);
    /* after a good run: damping work and the initial and final energies */
    void (*finish)(fe_run *r);
    const char *what;       /* what separates, for the warnings */
    const char *apart_note; /* the warning that the separation is judged, not proven */
} fe_law;

/* fe_run.c: run the scene for r (request fields and n set); returns its
   status, r->res filled on success, holding no allocation on failure. */
ci_status fe_run_solve(fe_run *r, const fe_law *law);

/* fe_scene_wall.c, fe_scene_drop.c */
extern const fe_law fe_wall_law;
extern const fe_law fe_drop_law;

#endif
