/* mb_hydro.h -- set-up physics of the native moored-body model (mirror of the Python reference).
 *
 * Mirrors, for ONE case, SI units throughout:
 *   moored_body/geometry.py           HullProfile.nodes() of scheme_a_hull() (fitted profile = build-time data,
 *                                     mb_hull_data.h written by fmu/native_data.py; never refitted in C)
 *   moored_body/body.py               Body / Mooring / Case derived quantities and range checks
 *   moored_body/waves.py              wavenumber (Eq. 3), depth_factors (Eq. A6), pm_spectrum (Eq. 13)
 *   moored_body/hydrodynamics.py      coefficients() of one case (B1-B3, Eqs. 5-8), excitation (Eq. A14)
 *   moored_body/equivalent_damping.py linear_damping (the rao fixed point), stochastic_damping (seaway)
 * Same algorithms, iterations, tolerances and convergence tests as the Python (tests/test_native_setup.py).
 *
 * Matrices are 5 x 5, row-major (a[5 * i + j]), degrees of freedom surge, sway, heave, pitch, yaw about O.
 * Complex excitation arrays are n x 5, row-major (f[5 * k + i] = F_0i(omega_k)), time factor exp(-i omega t).
 * Every function that can fail returns MB_OK or MB_ERROR and fills the MBError (message names the variable,
 * its value, the allowed range and the unit, like moored_body.errors.ParameterError restated by the FMU with
 * its FMI name, e.g. "case.cable_length: allowed (0, 36.576) (less than depth) m. Got: -1.0 m").
 * No globals, no allocation: MBCase and MBCoef are plain values (fixed-size arrays), copy them freely.
 */
#ifndef MB_HYDRO_H
#define MB_HYDRO_H

#include <complex.h>

#include "mb_sim.h"

/* strip quadrature: 24 Gauss-Legendre points on each of nose, parallel body, taper */
#define MB_GAUSS_POINTS 24
#define MB_MAX_NODES (3 * MB_GAUSS_POINTS)

/* the library's constants (moored_body/units.py, hydrodynamics.py, seaway.py) */
#define MB_FT 0.3048
#define MB_LBF 4.4482216152605
#define MB_SLUG (MB_LBF / MB_FT)
#define MB_G (32.174 * MB_FT)                       /* m/s^2 */
#define MB_RHO (1.9905 * MB_SLUG / (MB_FT * MB_FT * MB_FT)) /* kg/m^3 */

/* Body, mooring and case of one parameter set (body.py). */
typedef struct {
    /* hull (geometry.py, scheme_a_hull()) */
    double length, radius, tail_length, tail_radius; /* m */
    double volume;                                   /* m^3, sum(w pi R^2) */
    double lcb_from_nose;                            /* m */
    int n_nodes;                                     /* 48 or 72 (a segment of zero length has no nodes) */
    double s[MB_MAX_NODES];                          /* m, distance aft of the nose */
    double w[MB_MAX_NODES];                          /* m, quadrature weights */
    double r[MB_MAX_NODES];                          /* m, radius R(s) */
    double x[MB_MAX_NODES];                          /* m, body x of the nodes, x_nose - s (Body.body_x) */
    /* Body */
    double static_tension;    /* N, T_s */
    double zg;                /* m */
    double attachment_offset; /* m */
    double drag_coefficient;  /* 1 */
    double surge_drag;        /* kg/m */
    double buoyancy;          /* N, rho g V */
    double weight;            /* N, B - T_s (Eq. 1) */
    double mass;              /* kg, W / g */
    double x_g;               /* m, -attachment_offset */
    double x_b;               /* m, W x_G / B (Eq. 2) */
    double x_nose;            /* m, x_B + lcb_from_nose */
    double i_cg;              /* kg m^2, given or Table 1 interpolation */
    double i_y, i_z;          /* kg m^2, about O */
    /* Mooring */
    double depth;             /* m, INFINITY = deep */
    double cable_length;      /* m, h_B (INFINITY with deep water) */
    double submergence;       /* m, baseline depth (derived depth - h_B when finite) */
    double snap_tension;      /* N */
    int deep;                 /* depth is infinite */
    /* Case */
    double heading;           /* rad */
    double h_c;               /* m, h_B + R0 (INFINITY with deep water) */
    double axis_depth;        /* m, submergence - R0 */
    double inv_hb;            /* 1/m, 1/h_B (0 for an infinite cable) */
    double tension_margin;    /* N, min(T_s, T_snap - T_s) (Eq. 11, frequency_domain._tension_margin) */
} MBCase;

/* Coefficients of one case (hydrodynamics.Coefficients, its [0] entries), SI. */
typedef struct {
    double m, i_y, i_z, x_g, z_g, t_s, inv_hb, r0, cd, x_uu;
    double a11, a22, a33, a26, a35, a55, a66;      /* (B1-a..g), (B2) */
    double g22, g62, g26, g35, g55;                /* drag integrals (B3), m^2 .. m^4 */
    double heading, depth, h_c, axis_depth, x_nose;
    double c11, c15, c55;                          /* Eqs. (5)-(8) */
    double mass[25];      /* Coefficients.mass_matrix()[0] */
    double added[25];     /* Coefficients.added_mass_matrix()[0] */
    double restoring[25]; /* Coefficients.restoring_matrix()[0] (heave restrained: 0) */
} MBCoef;

/* The case of the parameters' case.* fields (scheme_a(**changes) as fmu build_case does: inertia_cg 0 = the
 * Table 1 interpolation, submergence used only in deep water), with every check of Body, Mooring and Case in
 * the Python order. MB_ERROR with the message of the first failing check. */
int mb_case_init(MBCase *c, const MBParams *p, MBError *err);

/* hydrodynamics.coefficients(case) (cannot fail for an initialised case). */
void mb_coefficients(const MBCase *c, MBCoef *k);

/* waves.wavenumber: K (rad/m) of omega (rad/s, finite, >= 0) at depth (m, INFINITY = deep); Newton as the
 * Python (50 iterations, |dy| <= 1e-14 y). MB_ERROR on a bad omega or no convergence. */
int mb_wavenumber(double omega, double depth, double *k, MBError *err);

/* waves.depth_factors: gamma, delta of Eq. (A6) at the axis (depth INFINITY: both exp(-K axis_depth)). */
void mb_depth_factors(double k, double depth, double h_c, double axis_depth, double *gamma, double *delta);

/* waves.pm_spectrum (m^2 s/rad) at omega (rad/s) for h_1/3 = hs (m, > 0); 0 for omega <= 0. */
double mb_pm_spectrum(double omega, double hs);

/* hydrodynamics.excitation(case, omega)[0]: f is n x 5 (complex N/m, N m/m per unit amplitude). */
int mb_excitation(const MBCase *c, const MBCoef *k, const double *omega, int n, double complex *f,
                  MBError *err);

/* equivalent_damping.linear_damping(case, omega, cda): the 5 x 5 B_ij of the converged RAO fixed point
 * (frequency_domain.rao, tol 1e-10, 200 iterations; closed-form pitch when X_uu = 0). MB_ERROR if the
 * fixed point does not converge or omega/cda are out of range. */
int mb_linear_damping(const MBCase *c, const MBCoef *k, double omega, double cda, double b[25], MBError *err);

/* equivalent_damping.stochastic_damping(case, waves, fk): the Gaussian linearisation of
 * seaway.significant(damping="stochastic") over linspace(omega_min, omega_max, 400) with the P-M spectrum
 * of hs (tol 1e-9, 300 iterations). fk: the simulator's excitation of its n wave components, n x 5 as
 * written by mb_excitation (modes it does not excite get no damping); NULL = no such test.
 * MB_ERROR if the iteration does not converge. */
int mb_stochastic_damping(const MBCase *c, const MBCoef *k, double hs, double omega_min, double omega_max,
                          const double complex *fk, int n, double b[25], MBError *err);

#endif
