/* mb_sim_setup.h -- what the stepping model takes from the set-up physics (mb_hydro.h), for one case.
 *
 * mb_sim_new fills it from mb_case_init / mb_coefficients / mb_excitation / the damping set-up; the tests
 * (fmu/native/tests/mb_sim_shim.c) fill it from the Python reference to hold the stepping alone to
 * moored_body.time_domain.Simulator. All arrays are borrowed (copied by mb_sim_new_setup). SI units.
 */
#ifndef MB_SIM_SETUP_H
#define MB_SIM_SETUP_H

#include "mb_sim.h"

typedef struct {
    double mass[25];       /* M + A about O (B1), row-major, kg, kg m, kg m^2 */
    double restoring[25];  /* Coefficients.restoring_matrix(): Eqs. (5)-(8), heave restrained (0) */
    double damping[25];    /* the linear damping B_ij (B3), zeros unless damping = linear */
    double body_mass;      /* kg, m = W/g */
    double zg;             /* m */
    double radius;         /* m, R0 */
    double length;         /* m, hull length */
    double x_g;            /* m */
    double static_tension; /* N */
    double snap_tension;   /* N, INFINITY if none */
    double tension_margin; /* N, Eq. (11): min(T_s, T_snap - T_s) */
    double cable_length;   /* m, h_B (INFINITY: infinite cable) */
    double inv_hb;         /* 1/m */
    double drag_coefficient, surge_drag; /* 1, kg/m */
    double heading;        /* rad */
    int n_strips;          /* <= MB_MAX_STRIPS */
    const double *x, *w, *r; /* strip nodes (body x), weights, radii, m */
    int n_waves;           /* wave components K */
    const double *omega, *amp, *phase; /* rad/s, m, rad */
    const double *fk;      /* excitation per unit amplitude, K x 5 complex as (re, im) pairs: fk[2 (5k + i)] */
    const double *wavenumber, *gamma, *delta; /* per component (orbital velocity); NULL if not used */
    const double *heading_k; /* rad, per component heading beta + theta_k of a short-crested sea (orbital velocity);
                              * NULL: every component at heading */
    int current;             /* MB_CURRENT_*: REPORT (0) Tables 4 and 5; GIVEN the two arrays below; NONE refused */
    const double *current_static, *current_derivatives; /* 4 and 8 (MBHull's), used with MB_CURRENT_GIVEN */
} MBSimSetup;

/* the simulator of the parameters p (waves/settings fields; case fields are taken from d) */
MBSim *mb_sim_new_setup(const MBParams *p, const MBSimSetup *d, MBError *err);

#endif
