/* mb_cable.h -- cable models of the native model (mirror of moored_body/cable.py and the external cable of
 * moored_body/time_domain.py).
 *
 * Attachment kinematics (cable.ElasticCable.vector): the attachment is on the body z axis R0 below O, yaw does
 * not move it and, with roll excluded, it sits at p = (x1 - R0 sin xi5, x2, h_B + x3 + R0 (1 - cos xi5))
 * relative to the anchor on the bottom below O at rest (so p = (0, 0, h_B) at rest).
 * Elastic cable: T = EA (l - l0)/l0 when stretched, 0 when slack, l0 = h_B / (1 + T_s/EA).
 * External cable: the line force F_in (earth frame, at the attachment) linearised about the communication-point
 * state p_n: F(q) = F_in - k_c e_n (e_n . (p(q) - p_n)), e_n = p_n/|p_n|; tension_linear = -e . F (e = p/|p|).
 */
#ifndef MB_CABLE_H
#define MB_CABLE_H

typedef struct {
    double r0, hb, ea, ts; /* m, m, N, N */
    double l0;             /* m, unstretched length */
    double k_axial;        /* N/m, EA/l0 */
} MBElasticCable;

void mb_cable_init(MBElasticCable *c, double r0, double hb, double ea, double ts);
/* anchor-to-attachment vector (m) for displacements q (hb: h_B, or 0 for an infinite cable) */
void mb_attachment(double r0, double hb, const double *q, double *p);
/* its velocity (m/s) for q, q' */
void mb_attachment_velocity(double r0, const double *q, const double *v, double *pv);
/* l - l0 (m), positive when taut */
double mb_cable_stretch(const MBElasticCable *c, const double *q);
/* generalised cable force at O (N, N m); returns the linear tension EA (l - l0)/l0 (N, negative when slack,
 * when the force is 0); r: the cable vector (m) if not NULL */
double mb_cable_force(const MBElasticCable *c, const double *q, double *f, double *r);
/* cable angle from the vertical (rad) of a cable vector */
double mb_cable_angle(const double *r);
/* generalised force (N, N m) at O of an earth-frame force at the attachment point of a body at q */
void mb_attachment_load(double r0, const double *q, const double *force, double *f);
/* external cable: the linearised force (N) at q and its pull along the chord (N, returned) */
double mb_external_force(double r0, double hb, const double *q, const double *f_in, double k_c, const double *pn,
                         double *force);

#endif
