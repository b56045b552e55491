/* mb_loads.h -- nonlinear hydrodynamic loads of the native model (mirror of moored_body/loads.py).
 *
 * Strip cross-flow drag (App. B): a section at x moving with the cross-flow velocity v = (v_y, v_z) relative to
 * the water feels -1/2 rho C_D 2R |v| v per unit length (2-D cross-flow magnitude); section velocity
 * (xi2' + x xi6', xi3' - x xi5') minus the water's; axial -X_uu |u| u.
 * Current (App. C): Table 4 static polynomials in velocity-component form, moments about O with the corrected
 * -x_G Z of Eq. (15a) (current._moment_terms), and Table 5 velocity derivatives, in the axes at rest.
 */
#ifndef MB_LOADS_H
#define MB_LOADS_H

#define MB_MAX_STRIPS 480 /* = MB_MAX_NODES of mb_sim.h: 20 pieces of 24 Gauss points */

typedef struct {
    int n;                     /* strip nodes */
    double x[MB_MAX_STRIPS];   /* m, body x of the nodes */
    double cn[MB_MAX_STRIPS];  /* N s^2/m^2, rho C_D R dx */
    double xcn[MB_MAX_STRIPS]; /* N s^2/m, x rho C_D R dx */
    double xuu;                /* kg/m, X_uu */
} MBStripDrag;

/* x, w, r: nodes, weights, radii (m); rho (kg/m^3), cd (1), xuu (kg/m) */
void mb_drag_init(MBStripDrag *d, int n, const double *x, const double *w, const double *r, double rho, double cd,
                  double xuu);
/* generalised drag (N, N m) for body velocities v (5) and the water's cross-flow (v_y[n]; v_z[n]) (NULL: none)
 * and axial velocity u_water (m/s) */
void mb_drag_force(const MBStripDrag *d, const double *v, const double *water, double u_water, double *f);

typedef struct {
    double z4, zz4, m4, mm4, y4, yy4, n4, nn4; /* Table 4, dimensional, about O */
    double zw, zq, mw, mq, yv, yr, nv, nr;     /* Table 5, dimensional, about O */
} MBCurrentLoads;

/* length (m) of the hull, x_g (m) of the CG relative to O, rho (kg/m^3); t4: Table 4 style z_w, z_ww, m_w, m_ww
 * (1, about the CG), t5: Table 5 style z_w, z_wdot, z_q, z_qdot, m_w, m_wdot, m_q, m_qdot (1, about O); NULL: the
 * report's Tables 4 and 5 (Scheme A) */
void mb_current_init(MBCurrentLoads *c, double length, double x_g, double rho, const double *t4, const double *t5);
/* earth vector -> body axes (yaw q[4], then pitch q[3], bow down), and back */
void mb_to_body(const double *q, double ex, double ey, double ez, double *bx, double *by, double *bz);
void mb_to_earth(const double *q, double fx, double fy, double fz, double *ex, double *ey, double *ez);
/* Table 4 force and moment (N, N m) at O of the current (cx, cy) (m/s, axes at rest) on the body at q */
void mb_current_static(const MBCurrentLoads *c, const double *q, double cx, double cy, double *f);
/* Table 5 velocity-derivative force and moment (N, N m) for the body's motion v in the current */
void mb_current_dynamic(const MBCurrentLoads *c, const double *q, const double *v, double cx, double cy,
                        double *f);

#endif
