/* mb_integrator.c -- matrix exponential, phi functions and exact harmonic integrals (see mb_integrator.h;
 * mirror of moored_body/integrator.py: ExponentialIntegrator.phi, .harmonic, ._van_loan). */
#include "mb_integrator.h"

#include <math.h>
#include <string.h>

/* c = a b, n x n */
static void cmul(int n, const double complex *a, const double complex *b, double complex *c)
{
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            c[i * n + j] = 0.0;
        for (int l = 0; l < n; l++) {
            double complex ail = a[i * n + l];
            if (ail == 0.0)
                continue;
            for (int j = 0; j < n; j++)
                c[i * n + j] += ail * b[l * n + j];
        }
    }
}

static double norm1(int n, const double complex *a)
{
    double best = 0.0;
    for (int j = 0; j < n; j++) {
        double s = 0.0;
        for (int i = 0; i < n; i++)
            s += cabs(a[i * n + j]);
        if (s > best)
            best = s;
    }
    return best;
}

double mb_csolve(int n, double complex *a, int m, double complex *rhs)
{
    double pmin = INFINITY;
    for (int c = 0; c < n; c++) {
        int piv = c;
        double big = cabs(a[c * n + c]);
        for (int r = c + 1; r < n; r++) {
            double v = cabs(a[r * n + c]);
            if (v > big) {
                big = v;
                piv = r;
            }
        }
        if (big < pmin)
            pmin = big;
        if (big == 0.0)
            return 0.0;
        if (piv != c) {
            for (int j = 0; j < n; j++) {
                double complex t = a[c * n + j];
                a[c * n + j] = a[piv * n + j];
                a[piv * n + j] = t;
            }
            for (int j = 0; j < m; j++) {
                double complex t = rhs[c * m + j];
                rhs[c * m + j] = rhs[piv * m + j];
                rhs[piv * m + j] = t;
            }
        }
        double complex d = a[c * n + c];
        for (int r = c + 1; r < n; r++) {
            double complex f = a[r * n + c] / d;
            if (f == 0.0)
                continue;
            for (int j = c + 1; j < n; j++)
                a[r * n + j] -= f * a[c * n + j];
            for (int j = 0; j < m; j++)
                rhs[r * m + j] -= f * rhs[c * m + j];
        }
    }
    for (int c = n - 1; c >= 0; c--) {
        for (int j = 0; j < m; j++) {
            double complex s = rhs[c * m + j];
            for (int l = c + 1; l < n; l++)
                s -= a[c * n + l] * rhs[l * m + j];
            rhs[c * m + j] = s / a[c * n + c];
        }
    }
    return pmin;
}

/* Pade coefficients b_0..b_m of degree m = 3, 5, 7, 9, 13 (Higham 2005, Table 2.3; scipy _expm) */
static const double PADE3[] = {120.0, 60.0, 12.0, 1.0};
static const double PADE5[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
static const double PADE7[] = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0};
static const double PADE9[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                               2162160.0, 110880.0, 3960.0, 90.0, 1.0};
static const double PADE13[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                                1187353796428800.0, 129060195264000.0, 10559470521600.0, 670442572800.0,
                                33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0};
/* theta_m: largest 1-norm for which the degree-m approximant is accurate to unit roundoff (Higham 2005) */
static const double THETA[] = {1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
                               2.097847961257068e0, 5.371920351148152e0};

void mb_expm(int n, const double complex *a, double complex *out, double complex *work)
{
    const int nn = n * n;
    double complex *as = work, *a2 = work + nn, *a4 = work + 2 * nn, *a6 = work + 3 * nn;
    double complex *u = work + 4 * nn, *v = work + 5 * nn, *t = work + 6 * nn, *p = work + 7 * nn,
                   *q = work + 8 * nn;
    double nrm = norm1(n, a);
    int s = 0;
    if (!(nrm > 0.0)) { /* zero matrix (or NaN: propagate) */
        for (int i = 0; i < nn; i++)
            out[i] = (nrm != nrm) ? NAN : 0.0;
        if (nrm == 0.0)
            for (int i = 0; i < n; i++)
                out[i * n + i] = 1.0;
        return;
    }
    memcpy(as, a, (size_t)nn * sizeof *as);
    const double *b = NULL;
    int m = 13;
    if (nrm <= THETA[0]) {
        b = PADE3, m = 3;
    } else if (nrm <= THETA[1]) {
        b = PADE5, m = 5;
    } else if (nrm <= THETA[2]) {
        b = PADE7, m = 7;
    } else if (nrm <= THETA[3]) {
        b = PADE9, m = 9;
    } else {
        b = PADE13;
        s = (int)ceil(log2(nrm / THETA[4]));
        if (s < 0)
            s = 0;
        double sc = ldexp(1.0, -s);
        for (int i = 0; i < nn; i++)
            as[i] *= sc;
    }
    cmul(n, as, as, a2);
    if (m == 13) {
        cmul(n, a2, a2, a4);
        cmul(n, a4, a2, a6);
        /* U = A [A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I] */
        for (int i = 0; i < nn; i++)
            t[i] = b[13] * a6[i] + b[11] * a4[i] + b[9] * a2[i];
        cmul(n, a6, t, p);
        for (int i = 0; i < nn; i++)
            p[i] += b[7] * a6[i] + b[5] * a4[i] + b[3] * a2[i];
        for (int i = 0; i < n; i++)
            p[i * n + i] += b[1];
        cmul(n, as, p, u);
        /* V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I */
        for (int i = 0; i < nn; i++)
            t[i] = b[12] * a6[i] + b[10] * a4[i] + b[8] * a2[i];
        cmul(n, a6, t, v);
        for (int i = 0; i < nn; i++)
            v[i] += b[6] * a6[i] + b[4] * a4[i] + b[2] * a2[i];
        for (int i = 0; i < n; i++)
            v[i * n + i] += b[0];
    } else {
        /* U = A sum_j b_{2j+1} A^{2j}, V = sum_j b_{2j} A^{2j} (powers of A2 by repeated products) */
        for (int i = 0; i < nn; i++) {
            p[i] = 0.0; /* odd sum */
            v[i] = 0.0;
        }
        for (int i = 0; i < n; i++) {
            p[i * n + i] = b[1];
            v[i * n + i] = b[0];
        }
        memcpy(t, a2, (size_t)nn * sizeof *t); /* t = A^{2j} */
        for (int j = 1; 2 * j <= m; j++) {
            for (int i = 0; i < nn; i++) {
                p[i] += b[2 * j + 1] * t[i];
                v[i] += b[2 * j] * t[i];
            }
            if (2 * j + 2 <= m) {
                cmul(n, t, a2, q);
                memcpy(t, q, (size_t)nn * sizeof *t);
            }
        }
        cmul(n, as, p, u);
    }
    /* (V - U) R = (V + U) */
    for (int i = 0; i < nn; i++) {
        p[i] = v[i] - u[i];
        out[i] = v[i] + u[i];
    }
    mb_csolve(n, p, n, out);
    for (int k = 0; k < s; k++) { /* squaring */
        cmul(n, out, out, t);
        memcpy(out, t, (size_t)nn * sizeof *t);
    }
}

void mb_phi(int n, const double *lin, double h, double *e, double *p1, double *p2h, double complex *work)
{
    const int N = 3 * n;
    double complex *z = work + MB_EXPM_WORK(MB_EXPM_MAX); /* N x N after the expm workspace */
    double complex ez[MB_EXPM_MAX * MB_EXPM_MAX];
    for (int i = 0; i < N * N; i++)
        z[i] = 0.0;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            z[i * N + j] = lin[i * n + j] * h;
        z[i * N + n + i] = h;          /* I h */
        z[(n + i) * N + 2 * n + i] = h; /* I h */
    }
    mb_expm(N, z, ez, work);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            e[i * n + j] = creal(ez[i * N + j]);
            p1[i * n + j] = creal(ez[i * N + n + j]);
            p2h[i * n + j] = creal(ez[i * N + 2 * n + j]) / h;
        }
}

int mb_harmonic(int n, const double *lin, const double *e, int k, const double complex *b, const double *omega,
                double h, double complex *w, double complex *work)
{
    int n_near = 0;
    double complex a[MB_STATE_MAX * MB_STATE_MAX], x[MB_STATE_MAX];
    double complex z[(MB_STATE_MAX + 1) * (MB_STATE_MAX + 1)], ez[(MB_STATE_MAX + 1) * (MB_STATE_MAX + 1)];
    for (int c = 0; c < k; c++) {
        double wc = omega[c];
        double complex rot = cexp(-I * wc * h); /* exp(-i omega_k h) */
        /* rhs = (E - e^{-i omega h} I) b_k, shift = L + i omega I */
        for (int i = 0; i < n; i++) {
            double complex s = 0.0;
            for (int j = 0; j < n; j++)
                s += e[i * n + j] * b[j * k + c];
            x[i] = s - rot * b[i * k + c];
            for (int j = 0; j < n; j++)
                a[i * n + j] = lin[i * n + j];
            a[i * n + i] += I * wc;
        }
        double pmin = mb_csolve(n, a, 1, x);
        if (pmin > MB_NEAR * (wc > 1.0 ? wc : 1.0)) {
            for (int i = 0; i < n; i++)
                w[i * k + c] = x[i];
            continue;
        }
        /* next to an undamped eigenvalue: the top-right block of exp([[L, b_k], [0, -i omega_k]] h) */
        n_near++;
        const int N = n + 1;
        for (int i = 0; i < N * N; i++)
            z[i] = 0.0;
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++)
                z[i * N + j] = lin[i * n + j] * h;
            z[i * N + n] = b[i * k + c] * h;
        }
        z[n * N + n] = -I * wc * h;
        mb_expm(N, z, ez, work);
        for (int i = 0; i < n; i++)
            w[i * k + c] = ez[i * N + n];
    }
    return n_near;
}
