/* mb_hydro_check.c -- a C driver over every function of mb_hydro.c, for the UBSan and valgrind runs of
 * tests/test_native_setup.py (test only). Prints one line per result; exit status 0 when every call
 * behaved (valid cases MB_OK with finite results, bad parameters MB_ERROR with a message).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mb_hydro.h"

static int failures = 0;

static void expect(int cond, const char *what)
{
    if (!cond) {
        printf("FAIL %s\n", what);
        failures++;
    }
}

static void nominal(MBParams *p)
{
    memset(p, 0, sizeof *p);
    p->depth = 120.0 * 0.3048;
    p->cable_length = 20.0 * 0.3048;
    p->submergence = 100.0 * 0.3048;
    p->static_tension = 60.0 * 4.4482216152605;
    p->snap_tension = INFINITY;
    p->heading = MB_PI;
    p->zg = (0.6833 - 0.875) * 0.3048;
    p->attachment_offset = 2.0 * 0.3048;
    p->drag_coefficient = 1.0;
}

static int finite_n(const double *v, int n)
{
    for (int i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static void run(const char *label, const MBParams *p)
{
    MBCase c;
    MBCoef k;
    MBError err;
    err.message[0] = '\0';
    if (mb_case_init(&c, p, &err) != MB_OK) {
        printf("FAIL %s: %s\n", label, err.message);
        failures++;
        return;
    }
    mb_coefficients(&c, &k);
    expect(finite_n(k.mass, 25) && finite_n(k.added, 25) && finite_n(k.restoring, 25), "coefficients finite");
    enum { N = 64 };
    double omega[N];
    double complex *f = malloc(sizeof(double complex) * 5 * N);
    if (!f) {
        printf("FAIL out of memory\n");
        failures++;
        return;
    }
    for (int i = 0; i < N; i++) {
        omega[i] = 0.1 + 0.04 * i;
    }
    expect(mb_excitation(&c, &k, omega, N, f, &err) == MB_OK, "excitation");
    double b[25];
    int rc = mb_linear_damping(&c, &k, 0.4, 0.3048, b, &err);
    expect(rc == MB_OK && finite_n(b, 25), "linear damping");
    printf("%s linear B55 %.17g B22 %.17g\n", label, b[18], b[6]);
    rc = mb_stochastic_damping(&c, &k, 3.048, 0.2, 1.6, f, N, b, &err);
    expect(rc == MB_OK && finite_n(b, 25), "stochastic damping");
    printf("%s stochastic B55 %.17g B22 %.17g\n", label, b[18], b[6]);
    rc = mb_stochastic_damping(&c, &k, 3.048, 0.2, 1.6, NULL, 0, b, &err);
    expect(rc == MB_OK, "stochastic damping without fk");
    free(f);
}

int main(void)
{
    MBParams p;
    nominal(&p);
    run("nominal", &p);
    p.heading = 2.2;
    p.surge_drag = 50.0; /* the iterated surge-pitch fixed point */
    p.inertia_cg = 3000.0;
    run("oblique", &p);
    nominal(&p);
    p.depth = p.cable_length = INFINITY;
    p.heading = MB_PI / 2;
    run("deep-beam", &p);

    /* refusals: MB_ERROR with a message naming the parameter */
    const struct {
        const char *name;
        size_t offset;
        double value;
    } bad[] = {
        {"case.cable_length", offsetof(MBParams, cable_length), -1.0},
        {"case.static_tension", offsetof(MBParams, static_tension), NAN},
        {"case.heading", offsetof(MBParams, heading), 1e300},
        {"case.zg", offsetof(MBParams, zg), -INFINITY},
        {"case.attachment_offset", offsetof(MBParams, attachment_offset), 3.2},
        {"case.cable_length", offsetof(MBParams, depth), 1e-300}, /* depth below the cable: Mooring names h_B */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        MBCase c;
        MBError err;
        nominal(&p);
        *(double *)((char *)&p + bad[i].offset) = bad[i].value;
        err.message[0] = '\0';
        int rc = mb_case_init(&c, &p, &err);
        printf("refused %s\n", err.message);
        expect(rc == MB_ERROR && strncmp(err.message, bad[i].name, strlen(bad[i].name)) == 0, bad[i].name);
    }
    double kk;
    MBError err;
    expect(mb_wavenumber(NAN, 10.0, &kk, &err) == MB_ERROR, "wavenumber NaN");
    expect(mb_wavenumber(1e-300, 1e-300, &kk, &err) == MB_OK, "wavenumber tiny");
    printf("%s\n", failures ? "FAILED" : "OK");
    return failures ? 1 : 0;
}
