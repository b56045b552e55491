/* mb_hydro_shim.c -- plain-double exports of mb_hydro.c for tests/test_native_setup.py (ctypes); test only.
 *
 * The case parameters come as an array of 11 doubles in this order: depth, cable_length, submergence,
 * static_tension, snap_tension, heading, zg, attachment_offset, drag_coefficient, surge_drag, inertia_cg.
 * Complex arrays are interleaved (re, im) doubles, i.e. numpy complex128. Messages go to msg (512 bytes).
 */
#include <string.h>

#include "mb_hydro.h"

#if defined(_WIN32)
#define SHIM_EXPORT __declspec(dllexport)
#else
#define SHIM_EXPORT __attribute__((visibility("default")))
#endif

static void params(const double *v, MBParams *p)
{
    memset(p, 0, sizeof *p);
    p->depth = v[0];
    p->cable_length = v[1];
    p->submergence = v[2];
    p->static_tension = v[3];
    p->snap_tension = v[4];
    p->heading = v[5];
    p->zg = v[6];
    p->attachment_offset = v[7];
    p->drag_coefficient = v[8];
    p->surge_drag = v[9];
    p->inertia_cg = v[10];
}

static int setup(const double *v, MBCase *c, MBCoef *k, char *msg)
{
    MBParams p;
    MBError err;
    params(v, &p);
    err.message[0] = '\0';
    int rc = mb_case_init(c, &p, &err);
    if (rc) {
        memcpy(msg, err.message, sizeof err.message);
        return rc;
    }
    mb_coefficients(c, k);
    return MB_OK;
}

SHIM_EXPORT int shim_sizeof_case(void) { return (int)sizeof(MBCase); }

/* out: volume, lcb_from_nose, buoyancy, weight, mass, x_g, x_b, x_nose, i_cg, i_y, i_z, submergence, h_c,
 * axis_depth, inv_hb, tension_margin (16); nodes: s, w, r, x (4 x MB_MAX_NODES) */
SHIM_EXPORT int shim_case(const double *v, double *out, double *nodes, int *n_nodes, char *msg)
{
    MBCase c;
    MBCoef k;
    int rc = setup(v, &c, &k, msg);
    if (rc) {
        return rc;
    }
    double o[16] = {c.volume, c.lcb_from_nose, c.buoyancy, c.weight, c.mass, c.x_g, c.x_b, c.x_nose, c.i_cg,
                    c.i_y, c.i_z, c.submergence, c.h_c, c.axis_depth, c.inv_hb, c.tension_margin};
    memcpy(out, o, sizeof o);
    *n_nodes = c.n_nodes;
    for (int i = 0; i < c.n_nodes; i++) {
        nodes[i] = c.s[i];
        nodes[MB_MAX_NODES + i] = c.w[i];
        nodes[2 * MB_MAX_NODES + i] = c.r[i];
        nodes[3 * MB_MAX_NODES + i] = c.x[i];
    }
    return MB_OK;
}

/* out: m i_y i_z x_g z_g t_s inv_hb r0 cd x_uu a11 a22 a33 a26 a35 a55 a66 g22 g62 g26 g35 g55 heading depth
 * h_c axis_depth x_nose c11 c15 c55 (30); mats: mass, added, restoring (75) */
SHIM_EXPORT int shim_coefficients(const double *v, double *out, double *mats, char *msg)
{
    MBCase c;
    MBCoef k;
    int rc = setup(v, &c, &k, msg);
    if (rc) {
        return rc;
    }
    double o[30] = {k.m,   k.i_y, k.i_z, k.x_g, k.z_g, k.t_s, k.inv_hb,  k.r0,   k.cd,         k.x_uu,
                    k.a11, k.a22, k.a33, k.a26, k.a35, k.a55, k.a66,     k.g22,  k.g62,        k.g26,
                    k.g35, k.g55, k.heading, k.depth, k.h_c, k.axis_depth, k.x_nose, k.c11, k.c15, k.c55};
    memcpy(out, o, sizeof o);
    memcpy(mats, k.mass, sizeof k.mass);
    memcpy(mats + 25, k.added, sizeof k.added);
    memcpy(mats + 50, k.restoring, sizeof k.restoring);
    return MB_OK;
}

SHIM_EXPORT int shim_wavenumber(double omega, double depth, double *k, char *msg)
{
    MBError err;
    err.message[0] = '\0';
    int rc = mb_wavenumber(omega, depth, k, &err);
    if (rc) {
        memcpy(msg, err.message, sizeof err.message);
    }
    return rc;
}

SHIM_EXPORT void shim_depth_factors(double k, double depth, double h_c, double axis_depth, double *out)
{
    mb_depth_factors(k, depth, h_c, axis_depth, out, out + 1);
}

SHIM_EXPORT double shim_pm_spectrum(double omega, double hs) { return mb_pm_spectrum(omega, hs); }

SHIM_EXPORT int shim_excitation(const double *v, const double *omega, int n, double *f, char *msg)
{
    MBCase c;
    MBCoef k;
    MBError err;
    int rc = setup(v, &c, &k, msg);
    if (rc) {
        return rc;
    }
    err.message[0] = '\0';
    rc = mb_excitation(&c, &k, omega, n, (double complex *)f, &err);
    if (rc) {
        memcpy(msg, err.message, sizeof err.message);
    }
    return rc;
}

/* out: surge, sway, pitch, yaw, tension (5 complex); ci: converged, iterations; amp: amplitude */
SHIM_EXPORT int shim_rao(const double *v, double omega, double cda, double tol, int max_iter, double *out, int *ci,
                         double *amp, char *msg)
{
    MBCase c;
    MBCoef k;
    MBError err;
    MBRao r;
    int rc = setup(v, &c, &k, msg);
    if (rc) {
        return rc;
    }
    err.message[0] = '\0';
    rc = mb_rao(&c, &k, omega, cda, tol, max_iter, &r, &err);
    if (rc) {
        memcpy(msg, err.message, sizeof err.message);
        return rc;
    }
    double complex x[5] = {r.surge, r.sway, r.pitch, r.yaw, r.tension};
    memcpy(out, x, sizeof x);
    ci[0] = r.converged;
    ci[1] = r.iterations;
    *amp = r.amplitude;
    return MB_OK;
}

SHIM_EXPORT int shim_linear_damping(const double *v, double omega, double cda, double *b, char *msg)
{
    MBCase c;
    MBCoef k;
    MBError err;
    int rc = setup(v, &c, &k, msg);
    if (rc) {
        return rc;
    }
    err.message[0] = '\0';
    rc = mb_linear_damping(&c, &k, omega, cda, b, &err);
    if (rc) {
        memcpy(msg, err.message, sizeof err.message);
    }
    return rc;
}

SHIM_EXPORT int shim_stochastic_damping(const double *v, double hs, double omega_min, double omega_max,
                                        const double *fk, int n, double *b, char *msg)
{
    MBCase c;
    MBCoef k;
    MBError err;
    int rc = setup(v, &c, &k, msg);
    if (rc) {
        return rc;
    }
    err.message[0] = '\0';
    rc = mb_stochastic_damping(&c, &k, hs, omega_min, omega_max, (const double complex *)fk, n, b, &err);
    if (rc) {
        memcpy(msg, err.message, sizeof err.message);
    }
    return rc;
}
