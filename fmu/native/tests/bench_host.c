/* bench_host.c -- a plain C host of the native time-domain model for tests/benchmarks/bench_native_model.py:
 * a 3 h Pierson-Moskowitz sea (or the duration given), prints the wall time per step and a checksum.
 * usage: bench_host DURATION_S DT_S HS_M N_COMPONENTS CABLE(0 taut,1 elastic,2 external) DAMPING(0 lin,1 quad) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mb_sim.h"

static double now(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc != 7) {
        fprintf(stderr, "usage: %s duration dt hs n_components cable damping\n", argv[0]);
        return 2;
    }
    MBParams p;
    mb_params_default(&p);
    double duration = atof(argv[1]), dt = atof(argv[2]);
    p.waves_kind = MB_WAVES_IRREGULAR;
    p.hs = atof(argv[3]);
    p.n_components = atoi(argv[4]);
    p.cable = atoi(argv[5]);
    p.damping = atoi(argv[6]);
    MBError err;
    double t0 = now();
    MBSim *s = mb_sim_new(&p, &err);
    if (!s) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    double t1 = now();
    clock_t c1 = clock();
    MBInputs u;
    memset(&u, 0, sizeof u);
    MBOutputs y;
    long n = (long)(duration / dt + 0.5);
    double sum = 0.0;
    for (long i = 0; i < n; i++) {
        if (mb_sim_step(s, dt, &u, &err) != MB_OK) {
            fprintf(stderr, "%s\n", err.message);
            return 1;
        }
        mb_sim_outputs(s, &u, &y);
        sum += y.pitch;
    }
    double t2 = now();
    clock_t c2 = clock();
    printf("setup_s %.6f steps %ld step_us %.4f cpu_step_us %.4f checksum %.17g pitch %.17g tension %.17g\n",
           t1 - t0, n, (t2 - t1) / (double)n * 1e6, (double)(c2 - c1) / CLOCKS_PER_SEC / (double)n * 1e6, sum,
           y.pitch, y.tension);
    mb_sim_free(s);
    return 0;
}
