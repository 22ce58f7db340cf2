/*
 * A small FMI 2.0 Co-Simulation test master, built for every platform an
 * archive has a binary for (natively, with mingw-w64 for win64, with the
 * aarch64 GNU toolchain for aarch64-linux) and run there (natively, under
 * wine, under qemu-user) by tests/python/test_cross_platforms.py.
 *
 *   master LIBRARY GUID SCENARIO OUTPUT [STATE]
 *
 * LIBRARY is the FMU's shared library, GUID its model description's guid.
 * SCENARIO is a text file of lines
 *
 *   step H            communication step size (hex bits of a double)
 *   steps N           number of doStep calls
 *   set K VR X        fmi2SetReal(VR, X) before step K (K = 0: in
 *                     initialisation mode); X as the hex bits of a double
 *   out VR            a Real output read with fmi2GetReal after every step
 *   save K            fmi2GetFMUstate before step K, then the round trips
 *                     below (the 10 steps after K must not set inputs)
 *
 * The master loads the library (dlopen / LoadLibrary) and resolves every
 * FMI 2.0 Co-Simulation function, instantiates it, sets up the experiment,
 * enters initialisation mode, sets the K = 0 inputs, exits initialisation,
 * steps N times, setting inputs when due and reading every output after
 * every step. At step `save` it gets the FMU state, steps 10 times, restores
 * the state and steps the same 10 again, then serialises the state,
 * deserialises it into a new state, restores that and steps the 10 a third
 * time: all three must give the same outputs, bit for bit. With STATE (the
 * serialised state another platform's binary wrote at `save`), it then
 * deserialises those bytes, steps the 10 from them and writes the outputs
 * as `foreign` rows, and carries on from its own state. After the last
 * step it checks that bad calls are refused with fmi2Error and a logged
 * message (a negative step size, an unknown value reference, corrupted
 * serialised bytes), that the instance still steps afterwards, that a
 * wrong GUID is refused at fmi2Instantiate, and terminates.
 *
 * OUTPUT gets, in binary mode (so the bytes do not depend on the C
 * library's text mode):
 *
 *   version V P                 fmi2GetVersion, fmi2GetTypesPlatform
 *   row K BITS BITS ...         after step K, every output as hex bits
 *   foreign K BITS BITS ...     the outputs after step K from STATE
 *   state SIZE HASH             serialised state at `save`: byte count and
 *                               FNV-1a 64 of the bytes (the bytes themselves
 *                               go to OUTPUT.state)
 *   check NAME ok|FAILED ...    one line per check
 *   end                         written last, when every check passed
 *
 * Exit status 0 when every check passed, 1 when one failed, 2 on a usage
 * or setup error. The FMI 2.0 types are declared here as the standard
 * defines them (fmi2TypesPlatform.h, fmi2FunctionTypes.h, "default" types
 * platform); the FMUs check their own signatures against the official
 * headers at compile time.
 */
#include <inttypes.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library_t;
#define open_library(path) LoadLibraryA(path)
#define library_symbol(lib, name) ((void *)GetProcAddress((lib), (name)))
#define close_library(lib) FreeLibrary(lib)
#else
#include <dlfcn.h>
typedef void *library_t;
#define open_library(path) dlopen((path), RTLD_NOW | RTLD_LOCAL)
#define library_symbol(lib, name) dlsym((lib), (name))
#define close_library(lib) dlclose(lib)
#endif

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);

typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* The functions the scenario calls. */
static struct {
    const char *(*GetVersion)(void);
    const char *(*GetTypesPlatform)(void);
    fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                 const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*FreeInstance)(fmi2Component);
    fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                                  fmi2Real);
    fmi2Status (*EnterInitializationMode)(fmi2Component);
    fmi2Status (*ExitInitializationMode)(fmi2Component);
    fmi2Status (*Terminate)(fmi2Component);
    fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
    fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
    fmi2Status (*GetFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SetFMUstate)(fmi2Component, fmi2FMUstate);
    fmi2Status (*FreeFMUstate)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*SerializedFMUstateSize)(fmi2Component, fmi2FMUstate, size_t *);
    fmi2Status (*SerializeFMUstate)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
    fmi2Status (*DeSerializeFMUstate)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
    fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
} fmi;

/* Every function an FMI 2.0 Co-Simulation FMU exports. */
static const char *const ALL_FUNCTIONS[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
};
#define N_FUNCTIONS (sizeof ALL_FUNCTIONS / sizeof ALL_FUNCTIONS[0])

#define MAX_VARS 256
#define MAX_SETS 1024
#define REPLAY 10

struct set {
    long step;
    fmi2ValueReference vr;
    fmi2Real value;
};

static struct {
    fmi2Real h;
    long steps, save;
    size_t n_out, n_set;
    fmi2ValueReference out[MAX_VARS];
    struct set sets[MAX_SETS];
} scenario = {0.0, 0, -1, 0, 0, {0}, {{0, 0, 0.0}}};

static FILE *output;
static const char *output_path;
static const char *state_path;
static int failures;
static int logged_errors;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    if (status >= fmi2Error) logged_errors++;
    fprintf(stderr, "[%s %d %s] ", instance ? instance : "?", (int)status,
            category ? category : "");
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static void die(const char *what, const char *detail) {
    fprintf(stderr, "master: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    exit(2);
}

static void check(const char *name, int ok, const char *detail) {
    fprintf(output, "check %s %s%s%s\n", name, ok ? "ok" : "FAILED", detail ? " " : "",
            detail ? detail : "");
    if (!ok) {
        failures++;
        fprintf(stderr, "master: check %s FAILED %s\n", name, detail ? detail : "");
    }
}

static void require(const char *call, fmi2Status status) {
    if (status != fmi2OK) {
        char text[64];
        snprintf(text, sizeof text, "status %d", (int)status);
        check(call, 0, text);
        fputs("end-with-failures\n", output);
        fclose(output);
        exit(1);
    }
}

static uint64_t bits_of(double x) {
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static double double_of(const char *hex) {
    uint64_t b = (uint64_t)strtoull(hex, NULL, 16);
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static void read_scenario(const char *path) {
    char line[256], a[64], b[64], c[64];
    FILE *f = fopen(path, "r");
    if (!f) die("cannot open scenario", path);
    while (fgets(line, sizeof line, f)) {
        char key[16];
        int n = sscanf(line, "%15s %63s %63s %63s", key, a, b, c);
        if (n <= 0 || key[0] == '#') continue;
        if (strcmp(key, "step") == 0 && n == 2) {
            scenario.h = double_of(a);
        } else if (strcmp(key, "steps") == 0 && n == 2) {
            scenario.steps = strtol(a, NULL, 10);
        } else if (strcmp(key, "save") == 0 && n == 2) {
            scenario.save = strtol(a, NULL, 10);
        } else if (strcmp(key, "set") == 0 && n == 4) {
            if (scenario.n_set == MAX_SETS) die("too many set lines", NULL);
            scenario.sets[scenario.n_set].step = strtol(a, NULL, 10);
            scenario.sets[scenario.n_set].vr = (fmi2ValueReference)strtoul(b, NULL, 10);
            scenario.sets[scenario.n_set].value = double_of(c);
            scenario.n_set++;
        } else if (strcmp(key, "out") == 0 && n == 2) {
            if (scenario.n_out == MAX_VARS) die("too many out lines", NULL);
            scenario.out[scenario.n_out++] = (fmi2ValueReference)strtoul(a, NULL, 10);
        } else {
            die("bad scenario line", line);
        }
    }
    fclose(f);
    if (!(scenario.h > 0.0) || scenario.steps <= 0) die("scenario needs step and steps", NULL);
    if (scenario.save >= 0 && scenario.save + REPLAY > scenario.steps)
        die("save too close to the end", NULL);
    for (size_t i = 0; i < scenario.n_set; i++) {
        long k = scenario.sets[i].step;
        if (scenario.save >= 0 && k > scenario.save && k < scenario.save + REPLAY)
            die("a set inside the replayed steps", NULL);
    }
}

static void *symbol(library_t lib, const char *name) {
    void *p = library_symbol(lib, name);
    if (!p) die("the library does not export", name);
    return p;
}

/* Apply the inputs due before step k. */
static void set_inputs(fmi2Component c, long k) {
    for (size_t i = 0; i < scenario.n_set; i++) {
        if (scenario.sets[i].step == k) {
            require("fmi2SetReal", fmi.SetReal(c, &scenario.sets[i].vr, 1, &scenario.sets[i].value));
        }
    }
}

static void get_outputs(fmi2Component c, fmi2Real *values) {
    if (scenario.n_out > 0) require("fmi2GetReal", fmi.GetReal(c, scenario.out, scenario.n_out, values));
}

static void write_values(const char *tag, long k, const fmi2Real *values) {
    fprintf(output, "%s %ld", tag, k);
    for (size_t i = 0; i < scenario.n_out; i++) fprintf(output, " %016" PRIx64, bits_of(values[i]));
    fputc('\n', output);
}

static void write_row(long k, const fmi2Real *values) { write_values("row", k, values); }

/* REPLAY steps from time *t (the FMU's time), outputs into rows. */
static void replay(fmi2Component c, fmi2Real *t, fmi2Real rows[REPLAY][MAX_VARS]) {
    for (int j = 0; j < REPLAY; j++) {
        require("fmi2DoStep", fmi.DoStep(c, *t, scenario.h, fmi2False));
        *t += scenario.h;
        get_outputs(c, rows[j]);
    }
}

static int same_rows(fmi2Real a[REPLAY][MAX_VARS], fmi2Real b[REPLAY][MAX_VARS]) {
    for (int j = 0; j < REPLAY; j++)
        for (size_t i = 0; i < scenario.n_out; i++)
            if (bits_of(a[j][i]) != bits_of(b[j][i])) return 0;
    return 1;
}

static uint64_t fnv1a(const fmi2Byte *bytes, size_t n) {
    uint64_t h = 0xcbf29ce484222325u;
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)bytes[i];
        h *= 0x100000001b3u;
    }
    return h;
}

/* fmi2 call refused with fmi2Error and a logged message. */
static void refused(const char *name, fmi2Status status, int logged_before) {
    char text[96];
    int logged = logged_errors - logged_before;
    snprintf(text, sizeof text, "status=%d logged=%d", (int)status, logged);
    check(name, status == fmi2Error && logged > 0, text);
}

int main(int argc, char **argv) {
    static fmi2Real first[REPLAY][MAX_VARS], second[REPLAY][MAX_VARS], third[REPLAY][MAX_VARS];
    fmi2Real values[MAX_VARS];
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    library_t lib;
    fmi2Component c;
    fmi2Real t = 0.0;
    size_t missing = 0;
    char text[128];

    if (argc != 5 && argc != 6) die("usage: master LIBRARY GUID SCENARIO OUTPUT [STATE]", NULL);
    if (argc == 6) state_path = argv[5];
    read_scenario(argv[3]);
    output_path = argv[4];
    output = fopen(output_path, "wb");
    if (!output) die("cannot write", argv[4]);

    lib = open_library(argv[1]);
    if (!lib) {
#ifdef _WIN32
        snprintf(text, sizeof text, "%s (LoadLibrary error %lu)", argv[1],
                 (unsigned long)GetLastError());
        die("cannot load", text);
#else
        die("cannot load", dlerror());
#endif
    }
    for (size_t i = 0; i < N_FUNCTIONS; i++) {
        if (!library_symbol(lib, ALL_FUNCTIONS[i])) {
            fprintf(stderr, "master: %s is not exported\n", ALL_FUNCTIONS[i]);
            missing++;
        }
    }
    snprintf(text, sizeof text, "%u/%u", (unsigned)(N_FUNCTIONS - missing), (unsigned)N_FUNCTIONS);
    check("exports", missing == 0, text);

#define RESOLVE(f) *(void **)(&fmi.f) = symbol(lib, "fmi2" #f)
    RESOLVE(GetVersion);
    RESOLVE(GetTypesPlatform);
    RESOLVE(Instantiate);
    RESOLVE(FreeInstance);
    RESOLVE(SetupExperiment);
    RESOLVE(EnterInitializationMode);
    RESOLVE(ExitInitializationMode);
    RESOLVE(Terminate);
    RESOLVE(GetReal);
    RESOLVE(SetReal);
    RESOLVE(GetFMUstate);
    RESOLVE(SetFMUstate);
    RESOLVE(FreeFMUstate);
    RESOLVE(SerializedFMUstateSize);
    RESOLVE(SerializeFMUstate);
    RESOLVE(DeSerializeFMUstate);
    RESOLVE(DoStep);

    fprintf(output, "version %s %s\n", fmi.GetVersion(), fmi.GetTypesPlatform());
    check("version", strcmp(fmi.GetVersion(), "2.0") == 0, NULL);

    c = fmi.Instantiate("cross", fmi2CoSimulation, argv[2], "file:///nonexistent/resources",
                        &callbacks, fmi2False, fmi2False);
    if (!c) die("fmi2Instantiate returned NULL", NULL);
    require("fmi2SetupExperiment", fmi.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    require("fmi2EnterInitializationMode", fmi.EnterInitializationMode(c));
    set_inputs(c, 0);
    require("fmi2ExitInitializationMode", fmi.ExitInitializationMode(c));

    for (long k = 0; k < scenario.steps; k++) {
        if (k > 0) set_inputs(c, k);
        if (k == scenario.save) {
            fmi2FMUstate saved = NULL, restored = NULL;
            fmi2Real t0 = t;
            size_t size = 0;
            fmi2Byte *bytes;
            int logged;

            require("fmi2GetFMUstate", fmi.GetFMUstate(c, &saved));
            replay(c, &t, first);
            require("fmi2SetFMUstate", fmi.SetFMUstate(c, saved));
            t = t0;
            replay(c, &t, second);
            check("state-get-set", same_rows(first, second), NULL);

            require("fmi2SerializedFMUstateSize", fmi.SerializedFMUstateSize(c, saved, &size));
            bytes = malloc(size ? size : 1);
            if (!bytes) die("out of memory", NULL);
            require("fmi2SerializeFMUstate", fmi.SerializeFMUstate(c, saved, bytes, size));
            fprintf(output, "state %lu %016" PRIx64 "\n", (unsigned long)size, fnv1a(bytes, size));
            {
                char path[4096];
                FILE *f;
                snprintf(path, sizeof path, "%s.state", output_path);
                f = fopen(path, "wb");
                if (!f || fwrite(bytes, 1, size, f) != size || fclose(f) != 0)
                    die("cannot write", path);
            }
            require("fmi2DeSerializeFMUstate", fmi.DeSerializeFMUstate(c, bytes, size, &restored));
            require("fmi2SetFMUstate", fmi.SetFMUstate(c, restored));
            t = t0;
            replay(c, &t, third);
            check("state-serialize-roundtrip", same_rows(first, third), NULL);

            /* Corrupted bytes (one flipped bit in the middle) are refused. */
            bytes[size / 2] ^= 0x10;
            logged = logged_errors;
            {
                fmi2FMUstate bad = NULL;
                refused("refuse-corrupted-state", fmi.DeSerializeFMUstate(c, bytes, size, &bad),
                        logged);
            }
            free(bytes);
            require("fmi2FreeFMUstate", fmi.FreeFMUstate(c, &saved));
            require("fmi2FreeFMUstate", fmi.FreeFMUstate(c, &restored));

            if (state_path) {
                /* A state serialised on another platform, then back to ours. */
                fmi2FMUstate ours = NULL, foreign = NULL;
                fmi2Real t_ours = t;
                size_t n;
                FILE *f = fopen(state_path, "rb");
                if (!f) die("cannot open", state_path);
                bytes = malloc(1 << 20);
                if (!bytes) die("out of memory", NULL);
                n = fread(bytes, 1, 1 << 20, f);
                fclose(f);
                require("fmi2GetFMUstate", fmi.GetFMUstate(c, &ours));
                require("fmi2DeSerializeFMUstate", fmi.DeSerializeFMUstate(c, bytes, n, &foreign));
                require("fmi2SetFMUstate", fmi.SetFMUstate(c, foreign));
                t = t0;
                replay(c, &t, second);
                for (int j = 0; j < REPLAY; j++) write_values("foreign", k + j, second[j]);
                require("fmi2SetFMUstate", fmi.SetFMUstate(c, ours));
                t = t_ours;
                require("fmi2FreeFMUstate", fmi.FreeFMUstate(c, &ours));
                require("fmi2FreeFMUstate", fmi.FreeFMUstate(c, &foreign));
                free(bytes);
            }
            for (int j = 0; j < REPLAY; j++) write_row(k + j, first[j]);
            k += REPLAY - 1;
            continue;
        }
        require("fmi2DoStep", fmi.DoStep(c, t, scenario.h, fmi2True));
        t += scenario.h;
        get_outputs(c, values);
        write_row(k, values);
    }

    /* Bad calls: refused with fmi2Error and a message, the instance unchanged. */
    {
        int logged = logged_errors;
        fmi2ValueReference unknown = 0x7ffffff0u;
        fmi2Real value;
        refused("refuse-negative-step", fmi.DoStep(c, t, -scenario.h, fmi2True), logged);
        logged = logged_errors;
        refused("refuse-zero-step", fmi.DoStep(c, t, 0.0, fmi2True), logged);
        logged = logged_errors;
        refused("refuse-wrong-time", fmi.DoStep(c, t + 1.0, scenario.h, fmi2True), logged);
        logged = logged_errors;
        refused("refuse-unknown-vr", fmi.GetReal(c, &unknown, 1, &value), logged);
        check("steps-after-refusals", fmi.DoStep(c, t, scenario.h, fmi2True) == fmi2OK, NULL);
    }
    {
        int logged = logged_errors;
        fmi2Component wrong = fmi.Instantiate("wrong-guid", fmi2CoSimulation,
                                              "{00000000-0000-0000-0000-000000000000}",
                                              "file:///nonexistent/resources", &callbacks,
                                              fmi2False, fmi2False);
        snprintf(text, sizeof text, "logged=%d", logged_errors - logged);
        check("refuse-wrong-guid", wrong == NULL && logged_errors > logged, text);
        if (wrong) fmi.FreeInstance(wrong);
    }
    check("terminate", fmi.Terminate(c) == fmi2OK, NULL);
    fmi.FreeInstance(c);
    close_library(lib);

    fputs(failures ? "end-with-failures\n" : "end\n", output);
    fclose(output);
    return failures ? 1 : 0;
}
