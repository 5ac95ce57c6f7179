/* fe_beam.h - one two-node corotational 2-D Euler-Bernoulli beam element
 * (docs/model.md, the finite element model; field notes "Corotational beams").
 *
 * Units: any consistent set (the solver uses l = E = rho = A = 1).  Lengths
 * in length units, angles in radians, forces in force units.  Nodal degrees
 * of freedom are the current position (x, y) and the rotation phi of the
 * node measured from the (stress-free) reference configuration.
 *
 * The element is a plain value: no allocation, no global state, no I/O. */
#ifndef FE_BEAM_H
#define FE_BEAM_H

typedef struct {
    double L0;     /* reference (stress-free) chord length */
    double cb0;    /* cos of the reference chord angle */
    double sb0;    /* sin of the reference chord angle */
    double EA, EI; /* axial and bending stiffness */
    double rhoA;   /* mass per unit length */
    double rhoI;   /* rotary inertia per unit length */
    int geometric; /* 1: local geometric term N L0/30 [[4,-1],[-1,4]] on the end moments */
} fe_beam;

/* Output of one force evaluation. */
typedef struct {
    double N;       /* axial force, tension positive */
    double M1, M2;  /* end moments */
    double Ln;      /* current chord length */
    double t1, t2;  /* end rotations relative to the chord, wrapped to (-pi, pi] */
    double U_axial; /* axial strain energy EA/(2 L0) d^2 */
    double U_bend;  /* bending strain energy EI/L0 (2 t1^2 + 2 t1 t2 + 2 t2^2) */
    double dt_crit; /* critical central-difference step 2/omega_max at length Ln */
} fe_beam_out;

/* Wrap an angle to (-pi, pi]. */
double fe_wrap(double a);

/* A point of the reference configuration, in length units. */
typedef struct {
    double x, y;
} fe_xy;

/* An element's section and material: stiffnesses in force units (EA) and
   force times length squared (EI), mass and rotary inertia per unit length. */
typedef struct {
    double EA, EI, rhoA, rhoI;
} fe_section;

/* Element from its reference end points a, b (distinct) and its section
   (both copied).  geometric: 0 (chord only) or 1. */
void fe_beam_init(fe_beam *el, fe_xy a, fe_xy b, fe_section s, int geometric);

/* Lumped translational mass rho A L0/2 and rotary inertia rho I L0/2 per node. */
double fe_beam_node_mass(const fe_beam *el);
double fe_beam_node_inertia(const fe_beam *el);

/* Raise the element's rotary inertia (rhoI) so that its rotational modes
   no longer limit the step below the axial one: rhoI = 3 rhoA r^2 / (1 - 12
   r^2/L0^2), r^2 = EI/EA, at least 3 times the physical value.  Elements
   shorter than sqrt(12) r keep theirs (their lateral mode exceeds the axial
   limit anyway).  The mass matrix then depends on the mesh, which is why it
   is an option, not the default (docs/model.md, the finite element model). */
void fe_beam_scale_inertia(fe_beam *el);

/* Critical step of the lumped element at chord length L and axial force N
   (tension positive): 2/omega_max with omega_max^2 = max(4 c^2/L^2,
   24 EI/(m L^3) + 6 EI/(L J) + N+ (2/(m L) + L/(6 J))), m = rho A L/2,
   J = rho I L/2 (c^2 = EA/rhoA), N+ = max(N, 0) (the L/(6 J) term only with
   the geometric term: the stiffening of the bending modes in tension).
   L > 0. */
double fe_beam_dt_crit(const fe_beam *el, double L, double N);

/* Internal (resisting) nodal force f = (fx1, fy1, m1, fx2, fy2, m2) for the
   nodal states q1 = (x1, y1, phi1), q2 = (x2, y2, phi2).  The equations of
   motion read M a = F_ext - f.  Basic deformations: d = Ln - L0, and
   t_i = wrap(phi_i - (beta - beta0)), beta the current chord angle.
   N = EA/L0 (d + g L0/30 (2 t1^2 - t1 t2 + 2 t2^2)) with g = geometric (the
   bowing term that makes the geometric moment term conservative; it vanishes
   for a straight element), M = EI/L0 [[4,2],[2,4]] t + g N L0/30 [[4,-1],[-1,4]] t.
   out may be NULL. */
void fe_beam_force(const fe_beam *el, const double q1[3], const double q2[3], double f[6],
                   fe_beam_out *out);

#endif
