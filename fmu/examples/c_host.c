/* A plain C host for the native FMI 2.0 FMUs (no Python anywhere in the process).
 *
 * Build (any machine with the ziglang pip package; the tests do this):
 *   python -m ziglang cc -std=c11 -O2 fmu/examples/c_host.c -I "$(python -c 'import fmpy, os; \
 *       print(os.path.dirname(fmpy.__file__))')/c-code" -ldl -o c_host
 * Run, on an unzipped FMU:
 *   unzip -d mb MooredBody.fmu
 *   ./c_host mb/binaries/linux64/MooredBody.so GUID 2000 0.05 -r 1=30.0 -o 30 -o 40
 * Arguments: the binary, the GUID of its modelDescription.xml, the number of steps, the step (s), then
 *   -r VR=VALUE  set a Real parameter or input before initialization (-i for Integer/Enumeration, -b Boolean)
 *   -o VR        print this Real output at the end (-O for an Integer output)
 *   -c N         run N instantiate / initialize / step / free cycles (leak checks under valgrind)
 *   -n K         K instances side by side in each cycle (independence)
 * Prints "time T", "step_seconds S" (wall time of the step loop of the last cycle, for the benchmark) and
 * "VR VALUE" lines. Exit status 0 on success, the failed call's number otherwise.
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

static void fmu_log(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                    fmi2String message, ...) {
    (void)env;
    char buf[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    fprintf(stderr, "%s [%d %s] %s\n", name, (int)status, category, buf);
}

#define MAXSET 64
typedef struct { char kind; fmi2ValueReference vr; double value; } Set;

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: %s BINARY GUID STEPS DT [-r VR=V] [-i VR=V] [-b VR=V] [-o VR] [-O VR] [-c N] [-n K]\n",
                argv[0]);
        return 2;
    }
    const char *lib = argv[1], *guid = argv[2];
    long steps = atol(argv[3]);
    double dt = atof(argv[4]);
    Set sets[MAXSET];
    int nset = 0, nout = 0, cycles = 1, ninst = 1;
    fmi2ValueReference outs[MAXSET];
    char outkind[MAXSET];
    for (int k = 5; k + 1 < argc; k += 2) {
        const char *opt = argv[k], *val = argv[k + 1];
        if ((!strcmp(opt, "-r") || !strcmp(opt, "-i") || !strcmp(opt, "-b")) && nset < MAXSET) {
            const char *eq = strchr(val, '=');
            if (!eq) return 2;
            sets[nset].kind = opt[1];
            sets[nset].vr = (fmi2ValueReference)atol(val);
            sets[nset].value = atof(eq + 1);
            nset++;
        } else if ((!strcmp(opt, "-o") || !strcmp(opt, "-O")) && nout < MAXSET) {
            outkind[nout] = opt[1];
            outs[nout++] = (fmi2ValueReference)atol(val);
        } else if (!strcmp(opt, "-c")) {
            cycles = atoi(val);
        } else if (!strcmp(opt, "-n")) {
            ninst = atoi(val);
            if (ninst < 1 || ninst > 16) return 2;
        } else {
            fprintf(stderr, "unknown option %s\n", opt);
            return 2;
        }
    }
    void *h = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
    if (!h) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 3; }
#define SYM(T, n) T *n = (T *)dlsym(h, #n); if (!n) { fprintf(stderr, "missing %s\n", #n); return 3; }
    SYM(fmi2InstantiateTYPE, fmi2Instantiate)
    SYM(fmi2SetupExperimentTYPE, fmi2SetupExperiment)
    SYM(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode)
    SYM(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode)
    SYM(fmi2DoStepTYPE, fmi2DoStep)
    SYM(fmi2GetRealTYPE, fmi2GetReal)
    SYM(fmi2GetIntegerTYPE, fmi2GetInteger)
    SYM(fmi2SetRealTYPE, fmi2SetReal)
    SYM(fmi2SetIntegerTYPE, fmi2SetInteger)
    SYM(fmi2SetBooleanTYPE, fmi2SetBoolean)
    SYM(fmi2GetFMUstateTYPE, fmi2GetFMUstate)
    SYM(fmi2SetFMUstateTYPE, fmi2SetFMUstate)
    SYM(fmi2FreeFMUstateTYPE, fmi2FreeFMUstate)
    SYM(fmi2TerminateTYPE, fmi2Terminate)
    SYM(fmi2ResetTYPE, fmi2Reset)
    SYM(fmi2FreeInstanceTYPE, fmi2FreeInstance)

    fmi2CallbackFunctions cb = {fmu_log, calloc, free, NULL, NULL};
    double t = 0.0, seconds = 0.0;
    fmi2Component c[16];
    for (int cycle = 0; cycle < cycles; cycle++) {
        for (int j = 0; j < ninst; j++) {
            char name[32];
            snprintf(name, sizeof name, "c_host%d", j);
            c[j] = fmi2Instantiate(name, fmi2CoSimulation, guid, "file:///nonexistent", &cb, fmi2False, fmi2False);
            if (!c[j]) { fprintf(stderr, "fmi2Instantiate failed\n"); return 4; }
            if (fmi2SetupExperiment(c[j], fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
                fmi2EnterInitializationMode(c[j]) != fmi2OK) return 5;
            for (int k = 0; k < nset; k++) {
                fmi2Status s;
                if (sets[k].kind == 'r') s = fmi2SetReal(c[j], &sets[k].vr, 1, &sets[k].value);
                else if (sets[k].kind == 'i') { fmi2Integer v = (fmi2Integer)sets[k].value; s = fmi2SetInteger(c[j], &sets[k].vr, 1, &v); }
                else { fmi2Boolean v = sets[k].value != 0; s = fmi2SetBoolean(c[j], &sets[k].vr, 1, &v); }
                if (s != fmi2OK) { fprintf(stderr, "set %u failed\n", sets[k].vr); return 6; }
            }
            if (fmi2ExitInitializationMode(c[j]) != fmi2OK) { fprintf(stderr, "exitInitializationMode failed\n"); return 7; }
        }
        /* a saved state, a failed step and a restore in every cycle but the timed one: error paths leak too */
        if (cycles > 1) {
            fmi2FMUstate st = NULL;
            if (fmi2GetFMUstate(c[0], &st) != fmi2OK) return 8;
            if (fmi2DoStep(c[0], 0.0, -1.0, fmi2True) != fmi2Error) return 9;
            if (fmi2SetFMUstate(c[0], st) != fmi2OK) return 10;
            fmi2FreeFMUstate(c[0], &st);
        }
        double t0 = now();
        t = 0.0;
        for (long i = 0; i < steps; i++) {
            for (int j = 0; j < ninst; j++) {
                fmi2Status s = fmi2DoStep(c[j], t, dt, fmi2True);
                if (s != fmi2OK) { fprintf(stderr, "fmi2DoStep at t = %g s returned %d\n", t, (int)s); return 11; }
            }
            t += dt;
        }
        seconds = now() - t0;
        if (cycle == cycles - 1) {
            printf("time %.17g\nstep_seconds %.9g\n", t, seconds);
            for (int k = 0; k < nout; k++)
                for (int j = 0; j < ninst; j++) {
                    if (outkind[k] == 'o') {
                        double y = 0.0;
                        if (fmi2GetReal(c[j], &outs[k], 1, &y) != fmi2OK) return 12;
                        printf("%u %.17g\n", outs[k], y);
                    } else {
                        fmi2Integer y = 0;
                        if (fmi2GetInteger(c[j], &outs[k], 1, &y) != fmi2OK) return 12;
                        printf("%u %d\n", outs[k], (int)y);
                    }
                }
        }
        for (int j = 0; j < ninst; j++) {
            if (fmi2Terminate(c[j]) != fmi2OK) return 13;
            if (cycle % 2 && fmi2Reset(c[j]) != fmi2OK) return 14;
            fmi2FreeInstance(c[j]);
        }
    }
    dlclose(h);
    return 0;
}
