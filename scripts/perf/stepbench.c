/* The FMUs' own compute for a fixed-step run, as a minimal C master
 * measures it: every FMU's fmi2DoStep, then each connection's
 * fmi2GetReal/fmi2SetReal, nothing recorded (or, with `read` items, the
 * recorded outputs read by one fmi2GetReal per FMU after every step, as
 * the runner reads them, and not written anywhere). scripts/perf/run_overhead.py
 * writes the plan (which binaries, parameter values, connections) and
 * compares this with the whole `actuator-fmus run` process.
 *
 *   cc -O2 -o stepbench stepbench.c -ldl
 *   ./stepbench PLAN      -> "steps N ns_per_step X" (CPU time of the steps:
 *                            the machine is shared, wall time would count
 *                            other jobs)
 *
 * PLAN, one item a line:
 *   steps N | step H | stop T
 *   fmu NAME LIBRARY GUID RESOURCE_URI
 *   real I VR VALUE | integer I VR VALUE | boolean I VR VALUE   (before init)
 *   link FROM_I FROM_VR TO_I TO_VR                               (Real)
 *   read I VR                                         (a Real output, read)
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The FMI 2.0 C types this master uses (fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef int fmi2Status; /* 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal */
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;
typedef fmi2Component (*Instantiate)(const char *, int, const char *, const char *,
                                     const fmi2CallbackFunctions *, int, int);
typedef fmi2Status (*Setup)(fmi2Component, int, double, double, int, double);
typedef fmi2Status (*Mode)(fmi2Component);
typedef fmi2Status (*SetReal)(fmi2Component, const unsigned *, size_t, const double *);
typedef fmi2Status (*GetReal)(fmi2Component, const unsigned *, size_t, double *);
typedef fmi2Status (*SetInteger)(fmi2Component, const unsigned *, size_t, const int *);
typedef fmi2Status (*DoStep)(fmi2Component, double, double, int);

typedef struct {
    fmi2Component c;
    SetReal set_real;
    GetReal get_real;
    SetInteger set_integer, set_boolean;
    DoStep do_step;
    Mode enter, exit_init, terminate;
    void (*free_instance)(fmi2Component);
} Fmu;

static void logger(void *env, const char *name, fmi2Status s, const char *cat, const char *msg, ...) {
    (void)env;
    (void)cat;
    if (s >= 2) {
        va_list ap;
        va_start(ap, msg);
        fprintf(stderr, "%s: ", name);
        vfprintf(stderr, msg, ap);
        fprintf(stderr, "\n");
        va_end(ap);
    }
}

static void *sym(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "stepbench: no %s\n", name);
        exit(2);
    }
    return f;
}

static void check(fmi2Status s, const char *what) {
    if (s > 1) {
        fprintf(stderr, "stepbench: %s returned %d\n", what, s);
        exit(2);
    }
}

#define MAX 16
#define MAX_LINKS 64

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: stepbench PLAN\n");
        return 2;
    }
    FILE *plan = fopen(argv[1], "r");
    if (!plan) {
        perror(argv[1]);
        return 2;
    }
    static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    Fmu fmus[MAX];
    int n = 0, links = 0;
    unsigned from_i[MAX_LINKS], from_vr[MAX_LINKS], to_i[MAX_LINKS], to_vr[MAX_LINKS];
    /* Per FMU: the value references of its outputs read after each step. */
    unsigned read_vr[MAX][MAX_LINKS];
    int reads[MAX] = {0};
    double read_values[MAX_LINKS];
    long steps = 0;
    double h = 0, stop = 0;
    char kind[32];
    while (fscanf(plan, "%31s", kind) == 1) {
        if (!strcmp(kind, "steps")) {
            check(fscanf(plan, "%ld", &steps) == 1 ? 0 : 3, "steps");
        } else if (!strcmp(kind, "step")) {
            check(fscanf(plan, "%lf", &h) == 1 ? 0 : 3, "step");
        } else if (!strcmp(kind, "stop")) {
            check(fscanf(plan, "%lf", &stop) == 1 ? 0 : 3, "stop");
        } else if (!strcmp(kind, "fmu")) {
            char name[256], lib[4096], guid[256], uri[4096];
            check(fscanf(plan, "%255s %4095s %255s %4095s", name, lib, guid, uri) == 4 ? 0 : 3, "fmu");
            void *l = dlopen(lib, RTLD_NOW | RTLD_LOCAL);
            if (!l) {
                fprintf(stderr, "stepbench: %s\n", dlerror());
                return 2;
            }
            Fmu *f = &fmus[n++];
            Instantiate inst = (Instantiate)sym(l, "fmi2Instantiate");
            f->set_real = (SetReal)sym(l, "fmi2SetReal");
            f->get_real = (GetReal)sym(l, "fmi2GetReal");
            f->set_integer = (SetInteger)sym(l, "fmi2SetInteger");
            f->set_boolean = (SetInteger)sym(l, "fmi2SetBoolean");
            f->do_step = (DoStep)sym(l, "fmi2DoStep");
            f->enter = (Mode)sym(l, "fmi2EnterInitializationMode");
            f->exit_init = (Mode)sym(l, "fmi2ExitInitializationMode");
            f->terminate = (Mode)sym(l, "fmi2Terminate");
            f->free_instance = (void (*)(fmi2Component))sym(l, "fmi2FreeInstance");
            f->c = inst(name, 1 /* fmi2CoSimulation */, guid, uri, &callbacks, 0, 0);
            if (!f->c) {
                fprintf(stderr, "stepbench: fmi2Instantiate(%s) failed\n", name);
                return 2;
            }
            check(((Setup)sym(l, "fmi2SetupExperiment"))(f->c, 0, 0.0, 0.0, 1, stop), "fmi2SetupExperiment");
            check(f->enter(f->c), "fmi2EnterInitializationMode");
        } else if (!strcmp(kind, "real")) {
            unsigned i, vr;
            double v;
            check(fscanf(plan, "%u %u %lf", &i, &vr, &v) == 3 ? 0 : 3, "real");
            check(fmus[i].set_real(fmus[i].c, &vr, 1, &v), "fmi2SetReal");
        } else if (!strcmp(kind, "integer") || !strcmp(kind, "boolean")) {
            unsigned i, vr;
            int v;
            check(fscanf(plan, "%u %u %d", &i, &vr, &v) == 3 ? 0 : 3, kind);
            SetInteger set = kind[0] == 'i' ? fmus[i].set_integer : fmus[i].set_boolean;
            check(set(fmus[i].c, &vr, 1, &v), kind);
        } else if (!strcmp(kind, "link")) {
            check(fscanf(plan, "%u %u %u %u", &from_i[links], &from_vr[links], &to_i[links], &to_vr[links]) == 4
                      ? 0
                      : 3,
                  "link");
            links++;
        } else if (!strcmp(kind, "read")) {
            unsigned i, vr;
            check(fscanf(plan, "%u %u", &i, &vr) == 2 && i < MAX && reads[i] < MAX_LINKS ? 0 : 3, "read");
            read_vr[i][reads[i]++] = vr;
        } else {
            fprintf(stderr, "stepbench: unknown plan item %s\n", kind);
            return 2;
        }
    }
    for (int i = 0; i < n; i++) check(fmus[i].exit_init(fmus[i].c), "fmi2ExitInitializationMode");
    double v;
    for (int k = 0; k < links; k++) {
        fmus[from_i[k]].get_real(fmus[from_i[k]].c, &from_vr[k], 1, &v);
        fmus[to_i[k]].set_real(fmus[to_i[k]].c, &to_vr[k], 1, &v);
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
    for (long s = 0; s < steps; s++) {
        double t = s * h;
        for (int i = 0; i < n; i++) check(fmus[i].do_step(fmus[i].c, t, h, 1), "fmi2DoStep");
        for (int k = 0; k < links; k++) {
            fmus[from_i[k]].get_real(fmus[from_i[k]].c, &from_vr[k], 1, &v);
            fmus[to_i[k]].set_real(fmus[to_i[k]].c, &to_vr[k], 1, &v);
        }
        for (int i = 0; i < n; i++)
            if (reads[i]) check(fmus[i].get_real(fmus[i].c, read_vr[i], reads[i], read_values), "fmi2GetReal");
    }
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t1);
    double ns = (t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec);
    for (int i = 0; i < n; i++) {
        fmus[i].terminate(fmus[i].c);
        fmus[i].free_instance(fmus[i].c);
    }
    printf("steps %ld ns_per_step %.1f\n", steps, ns / (double)steps);
    return 0;
}
