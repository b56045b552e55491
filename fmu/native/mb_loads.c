/* mb_loads.c -- strip drag and current loads (see mb_loads.h; moored_body/loads.py, current.py). */
#include "mb_loads.h"

#include <math.h>

/* Table 4 (moments about the CG), current.StaticCoefficients: z_w, z_ww, m_w, m_ww */
static const double TABLE_4[4] = {-0.00676, -0.05771, 0.00571, -0.00680};
/* Table 5 (moments about O), current.StabilityDerivatives: z_w, z_wdot, z_q, z_qdot, m_w, m_wdot, m_q, m_qdot */
static const double TABLE_5[8] = {-0.01090, -0.00899, -0.00377, -0.00068, 0.00435, -0.00081, -0.00181, -0.00082};

void mb_drag_init(MBStripDrag *d, int n, const double *x, const double *w, const double *r, double rho, double cd,
                  double xuu)
{
    d->n = n;
    for (int i = 0; i < n; i++) {
        d->x[i] = x[i];
        d->cn[i] = rho * cd * r[i] * w[i]; /* rho C_D R dx (StripDrag.cn) */
        d->xcn[i] = x[i] * d->cn[i];
    }
    d->xuu = xuu;
}

void mb_drag_force(const MBStripDrag *d, const double *v, const double *water, double u_water, double *f)
{
    const int n = d->n;
    double gy[MB_MAX_STRIPS], gz[MB_MAX_STRIPS];
    for (int i = 0; i < n; i++) { /* vectorisable: the section velocities and |v| v */
        double vy = v[1] + d->x[i] * v[4]; /* sway + x yaw rate */
        double vz = v[2] - d->x[i] * v[3]; /* heave - x pitch rate */
        if (water) {
            vy -= water[i];
            vz -= water[n + i];
        }
        double s = sqrt(vy * vy + vz * vz); /* 2-D cross-flow magnitude (np.hypot to round-off) */
        gy[i] = vy * s;
        gz[i] = vz * s;
    }
    double f1[2] = {0.0, 0.0}, f2[2] = {0.0, 0.0}, f3[2] = {0.0, 0.0}, f4[2] = {0.0, 0.0};
    for (int i = 0; i < n; i++) { /* two partial sums per component */
        int j = i & 1;
        f1[j] -= d->cn[i] * gy[i];  /* F2 = -int rho C_D R |v| v_y dx */
        f4[j] -= d->xcn[i] * gy[i]; /* M6 = int x fy */
        f2[j] -= d->cn[i] * gz[i];  /* F3 */
        f3[j] += d->xcn[i] * gz[i]; /* M5 = -int x fz */
    }
    f[0] = 0.0;
    f[1] = f1[0] + f1[1];
    f[2] = f2[0] + f2[1];
    f[3] = f3[0] + f3[1];
    f[4] = f4[0] + f4[1];
    if (d->xuu != 0.0) {
        double u = v[0] - u_water;
        f[0] -= d->xuu * fabs(u) * u; /* -X_uu |u| u */
    }
}

void mb_current_init(MBCurrentLoads *c, double length, double x_g, double rho, const double *t4, const double *t5)
{
    const double *s4 = t4 ? t4 : TABLE_4, *s5 = t5 ? t5 : TABLE_5;
    const double T4_Z_W = s4[0], T4_Z_WW = s4[1], T4_M_W = s4[2], T4_M_WW = s4[3];
    const double T5_Z_W = s5[0], T5_Z_Q = s5[2], T5_M_W = s5[4], T5_M_Q = s5[6];
    double h = 0.5 * rho;
    double f2 = h * pow(length, 2), f3 = h * pow(length, 3), f4 = h * pow(length, 4);
    double xg = x_g / length;
    double lin = T4_M_W - xg * T4_Z_W;   /* Eq. (15a), corrected sign of the x_G Z term */
    double quad = T4_M_WW - xg * T4_Z_WW; /* Eq. (15a), corrected */
    c->z4 = f2 * T4_Z_W;
    c->zz4 = f2 * T4_Z_WW;
    c->m4 = f3 * lin;
    c->mm4 = f3 * quad;
    c->y4 = f2 * T4_Z_W; /* Y'_v = Z'_w */
    c->yy4 = f2 * T4_Z_WW;
    c->n4 = -c->m4; /* N_O = -M_O (N'_v = -M'_w) */
    c->nn4 = -c->mm4;
    c->zw = f2 * T5_Z_W;
    c->zq = f3 * T5_Z_Q;
    c->mw = f3 * T5_M_W;
    c->mq = f4 * T5_M_Q;
    c->yv = f2 * T5_Z_W;    /* Y'_v = Z'_w */
    c->yr = f3 * -T5_Z_Q;   /* Y'_r = -Z'_q */
    c->nv = f3 * -T5_M_W;   /* N'_v = -M'_w */
    c->nr = f4 * T5_M_Q;    /* N'_r = M'_q */
}

void mb_to_body(const double *q, double ex, double ey, double ez, double *bx, double *by, double *bz)
{
    double c6 = cos(q[4]), s6 = sin(q[4]);
    double c5 = cos(q[3]), s5 = sin(q[3]);
    double u1 = ex * c6 + ey * s6;
    double v1 = -ex * s6 + ey * c6;
    *bx = u1 * c5 - ez * s5;
    *by = v1;
    *bz = u1 * s5 + ez * c5;
}

void mb_to_earth(const double *q, double fx, double fy, double fz, double *ex, double *ey, double *ez)
{
    double c6 = cos(q[4]), s6 = sin(q[4]);
    double c5 = cos(q[3]), s5 = sin(q[3]);
    double x1 = fx * c5 + fz * s5, z = -fx * s5 + fz * c5;
    *ex = x1 * c6 - fy * s6;
    *ey = x1 * s6 + fy * c6;
    *ez = z;
}

void mb_current_static(const MBCurrentLoads *c, const double *q, double cx, double cy, double *f)
{
    double u, v, w;
    mb_to_body(q, -cx, -cy, 0.0, &u, &v, &w); /* body relative to the water */
    double cc = hypot(v, w);
    double z = c->z4 * u * w + c->zz4 * w * cc; /* Table 4, Eq. (15a) */
    double m = c->m4 * u * w + c->mm4 * w * cc;
    double y = c->y4 * u * v + c->yy4 * v * cc; /* Table 4, Eq. (15b) */
    double n = c->n4 * u * v + c->nn4 * v * cc;
    mb_to_earth(q, 0.0, y, z, &f[0], &f[1], &f[2]);
    f[3] = m;
    f[4] = n;
}

void mb_current_dynamic(const MBCurrentLoads *c, const double *q, const double *v, double cx, double cy,
                        double *f)
{
    double u, dummy, vm, wm;
    mb_to_body(q, -cx, -cy, 0.0, &u, &dummy, &wm);
    mb_to_body(q, v[0], v[1], v[2], &dummy, &vm, &wm);
    double au = fabs(u);
    double z = c->zw * u * wm + c->zq * au * v[3]; /* Table 5, (C1)-(C2) */
    double m = c->mw * u * wm + c->mq * au * v[3];
    double y = c->yv * u * vm + c->yr * au * v[4]; /* Table 5, (C8)-(C9) */
    double n = c->nv * u * vm + c->nr * au * v[4];
    mb_to_earth(q, 0.0, y, z, &f[0], &f[1], &f[2]);
    f[3] = m;
    f[4] = n;
}
