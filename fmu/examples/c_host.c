/* A minimal C host for MooredBody.fmu (FMI 2.0 Co-Simulation), to show what a non-Python host needs.
 *
 * The FMU's binary is pythonfmu's wrapper: it calls the CPython C API of the interpreter in the
 * process and links no libpython itself.  This host links libpython and starts the interpreter
 * before it loads the FMU (then the wrapper neither starts nor finalizes it; finalizing an
 * interpreter that has imported scipy from the wrapper's own thread crashes at process exit).
 *
 * Build (Linux):
 *   cc fmu/examples/c_host.c -I "$(python3 -c 'import fmpy, os; print(os.path.dirname(fmpy.__file__))')/c-code" \
 *      $(python3-config --includes) $(python3-config --ldflags --embed) -ldl -o c_host
 * Run, on an unzipped FMU:
 *   unzip -d mb MooredBody.fmu && ./c_host mb MooredBody 2000 0.05 motion.pitch=36
 * The interpreter must find numpy and scipy: set PYTHONHOME (and PYTHONPATH to a site-packages
 * that has them) if it is not the interpreter the host was linked against.
 * Prints the final time and each requested value reference.  Exit status 0 on success.
 */
#include <Python.h>

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"


static void fmu_log(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                    fmi2String message, ...) {
    (void)env;
    fprintf(stderr, "%s [status %d, %s]: %s\n", name, (int)status, category, message);
}

int main(int argc, char **argv) {
    if (argc < 6) {
        fprintf(stderr, "usage: %s UNZIPPED_DIR MODEL_IDENTIFIER STEPS DT NAME=VR [NAME=VR ...]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1], *id = argv[2];
    int steps = atoi(argv[3]);
    double dt = atof(argv[4]);
    char lib[4096], uri[4096];
    snprintf(lib, sizeof lib, "%s/binaries/linux64/%s.so", dir, id);
    char *abs = realpath(dir, NULL);
    if (!abs) { perror(dir); return 2; }
    snprintf(uri, sizeof uri, "file://%s/resources", abs);
    free(abs);

    Py_Initialize();                      /* the host owns the interpreter ... */
    PyThreadState *main_state = PyEval_SaveThread();  /* ... and releases the GIL for the FMU */

    void *h = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
    if (!h) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 3; }
#define SYM(T, n) T *n = (T *)dlsym(h, #n); if (!n) { fprintf(stderr, "missing %s\n", #n); return 3; }
    SYM(fmi2InstantiateTYPE, fmi2Instantiate)
    SYM(fmi2SetupExperimentTYPE, fmi2SetupExperiment)
    SYM(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode)
    SYM(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode)
    SYM(fmi2DoStepTYPE, fmi2DoStep)
    SYM(fmi2GetRealTYPE, fmi2GetReal)
    SYM(fmi2TerminateTYPE, fmi2Terminate)
    SYM(fmi2FreeInstanceTYPE, fmi2FreeInstance)

    fmi2CallbackFunctions cb = {fmu_log, calloc, free, NULL, NULL};
    /* pythonfmu does not check the GUID */
    fmi2Component c = fmi2Instantiate("c_host", fmi2CoSimulation, "", uri, &cb, fmi2False, fmi2True);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 4; }
    if (fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) > fmi2Warning ||
        fmi2EnterInitializationMode(c) > fmi2Warning || fmi2ExitInitializationMode(c) > fmi2Warning) {
        fprintf(stderr, "initialization failed\n");
        return 4;
    }
    double t = 0.0;
    int status = 0;
    for (int i = 0; i < steps; i++) {
        fmi2Status s = fmi2DoStep(c, t, dt, fmi2True);
        if (s != fmi2OK) { fprintf(stderr, "fmi2DoStep at t = %g s returned %d\n", t, (int)s); status = 5; break; }
        t += dt;
    }
    printf("time %.17g\n", t);
    for (int k = 5; k < argc; k++) {
        char *eq = strchr(argv[k], '=');
        if (!eq) continue;
        fmi2ValueReference vr = (fmi2ValueReference)atoi(eq + 1);
        double y = 0.0;
        fmi2GetReal(c, &vr, 1, &y);
        printf("%.*s %.17g\n", (int)(eq - argv[k]), argv[k], y);
    }
    fmi2Terminate(c);
    fmi2FreeInstance(c);
    PyEval_RestoreThread(main_state);
    return status;  /* no Py_Finalize: the process ends with the interpreter alive */
}
