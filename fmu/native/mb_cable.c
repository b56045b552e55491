/* mb_cable.c -- elastic and external cable (see mb_cable.h; moored_body/cable.py, time_domain.py). */
#include "mb_cable.h"

#include <math.h>

void mb_cable_init(MBElasticCable *c, double r0, double hb, double ea, double ts)
{
    c->r0 = r0;
    c->hb = hb;
    c->ea = ea;
    c->ts = ts;
    c->l0 = hb / (1.0 + ts / ea); /* unstretched length: T_s at rest */
    c->k_axial = ea / c->l0;
}

void mb_attachment(double r0, double hb, const double *q, double *p)
{
    p[0] = q[0] - r0 * sin(q[3]);
    p[1] = q[1];
    p[2] = hb + q[2] + r0 * (1.0 - cos(q[3]));
}

void mb_attachment_velocity(double r0, const double *q, const double *v, double *pv)
{
    pv[0] = v[0] - r0 * cos(q[3]) * v[3];
    pv[1] = v[1];
    pv[2] = v[2] + r0 * sin(q[3]) * v[3];
}

double mb_cable_stretch(const MBElasticCable *c, const double *q)
{
    double r[3];
    mb_attachment(c->r0, c->hb, q, r);
    return sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) - c->l0;
}

void mb_attachment_load(double r0, const double *q, const double *force, double *f)
{
    double ax = -r0 * sin(q[3]), az = -r0 * cos(q[3]); /* arm from O */
    f[0] = force[0];
    f[1] = force[1];
    f[2] = force[2];
    f[3] = az * force[0] - ax * force[2];
    f[4] = ax * force[1];
}

double mb_cable_force(const MBElasticCable *c, const double *q, double *f, double *r)
{
    double rr[3];
    double *v = r ? r : rr;
    mb_attachment(c->r0, c->hb, q, v);
    double length = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double t = c->ea * (length - c->l0) / c->l0;
    if (t <= 0.0) {
        for (int i = 0; i < 5; i++)
            f[i] = 0.0;
        return t;
    }
    double fe[3] = {-t * v[0] / length, -t * v[1] / length, -t * v[2] / length};
    mb_attachment_load(c->r0, q, fe, f);
    return t;
}

double mb_cable_angle(const double *r)
{
    return atan2(hypot(r[0], r[1]), r[2]);
}

double mb_external_force(double r0, double hb, const double *q, const double *f_in, double k_c, const double *pn,
                         double *force)
{
    double p[3];
    mb_attachment(r0, hb, q, p);
    double fx = f_in[0], fy = f_in[1], fz = f_in[2];
    if (k_c != 0.0) {
        double ln = sqrt(pn[0] * pn[0] + pn[1] * pn[1] + pn[2] * pn[2]);
        double ex = pn[0] / ln, ey = pn[1] / ln, ez = pn[2] / ln;
        double d = k_c * (ex * (p[0] - pn[0]) + ey * (p[1] - pn[1]) + ez * (p[2] - pn[2]));
        fx = fx - d * ex;
        fy = fy - d * ey;
        fz = fz - d * ez;
    }
    force[0] = fx;
    force[1] = fy;
    force[2] = fz;
    double length = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return -(p[0] * fx + p[1] * fy + p[2] * fz) / length;
}
