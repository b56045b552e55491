/* mb_integrator.h -- exponential integrator of the native model (mirror of moored_body/integrator.py).
 *
 * y' = L y + Re(sum_k b_k c_k e^{-i omega_k t}) + N(y, t): the linear part and every harmonic component are
 * integrated exactly over a step h, N by ETD2RK (Cox & Matthews, J. Comput. Phys. 176, 2002, Eqs. 20-22).
 * E = exp(L h), P1 = h phi1(L h), P2 = h^2 phi2(L h) from one Van Loan block exponential (Van Loan, IEEE TAC
 * 23, 1978); W_k = (L + i omega_k)^-1 (E - e^{-i omega_k h}) b_k, or the block exponential of
 * [[L, b_k], [0, -i omega_k]] h next to an undamped resonance. The matrix exponential is the Pade(13)
 * scaling-and-squaring of Higham (SIAM J. Matrix Anal. Appl. 26, 2005), as scipy.linalg.expm, in complex
 * arithmetic (real matrices give real results exactly). Matrices are row-major; no allocation: the caller
 * passes a workspace of MB_EXPM_WORK(n) complex values (the simulator allocates it once).
 */
#ifndef MB_INTEGRATOR_H
#define MB_INTEGRATOR_H

#include <complex.h>

#define MB_STATE_MAX 10                    /* states: q and q' of 5 degrees of freedom */
#define MB_EXPM_MAX (3 * MB_STATE_MAX)     /* largest exponential: the 3n x 3n block of mb_phi */
#define MB_EXPM_WORK(n) (9 * (n) * (n))    /* workspace of mb_expm (complex values) */
#define MB_WORK_SIZE (MB_EXPM_WORK(MB_EXPM_MAX) + MB_EXPM_MAX * MB_EXPM_MAX) /* of mb_phi/mb_harmonic */
/* relative distance of -i omega_k to an eigenvalue of L (here: the smallest LU pivot of L + i omega_k,
 * relative to max(1, omega_k)) below which W_k uses the block exponential (integrator.NEAR) */
#define MB_NEAR 1e-3

/* exp(a) of an n x n complex matrix, n <= MB_EXPM_MAX; work: MB_EXPM_WORK(n) values */
void mb_expm(int n, const double complex *a, double complex *out, double complex *work);

/* E = exp(L h), P1 = h phi1(L h), P2/h = h phi2(L h) of an n x n real L, n <= MB_STATE_MAX; work: MB_WORK_SIZE */
void mb_phi(int n, const double *lin, double h, double *e, double *p1, double *p2h, double complex *work);

/* W (n x k complex, row-major w[i * k + j]) for step h: b is n x k (row-major), omega k values, e = exp(L h).
 * Returns the number of components that used the block exponential. */
int mb_harmonic(int n, const double *lin, const double *e, int k, const double complex *b, const double *omega,
                double h, double complex *w, double complex *work);

/* solve a x = rhs (n x n complex, partial pivoting; a and rhs overwritten, rhs (n x m) becomes x);
 * returns the smallest pivot magnitude (0: singular) */
double mb_csolve(int n, double complex *a, int m, double complex *rhs);

#endif
