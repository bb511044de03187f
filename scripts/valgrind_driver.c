/* A plain C master for scripts/valgrind.sh: one full FMI 2.0 co-simulation lifecycle of an FMU
 * loaded from its unpacked tree (target/fmu/<id>), with everything a master may do on the way:
 * a refused instantiation, debug logging, parameters, initialization, outputs, steps, FMU
 * states (get, set, serialize, deserialize, a truncated state), a discarded step (the plant's
 * dive into the ground), reset, terminate, free. Exits non-zero if any call misbehaves;
 * valgrind judges the memory.  Usage: valgrind_driver <unpacked-fmu-dir> <modelIdentifier> */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *comp_t;
typedef int status_t;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void *step_finished;
    void *env;
} callbacks_t;

/* The logger: the test masters' variadic C logger (one source for all of them), which formats
 * the message and hands it to `on_message` through componentEnvironment (`log_env`). */
#include "../crates/test-kit/src/c_logger.c"

static int errors_logged = 0;
static void on_message(void *env, const char *name, int status, const char *cat, const char *text) {
    if (status >= 3) errors_logged++;
    (void)env; (void)name;
    if (getenv("DRIVER_VERBOSE")) fprintf(stderr, "[%d %s] %s\n", status, cat, text);
}
static struct { animalopter_logger_sink_t sink; } log_env = {on_message};

static void *lib;
static void *sym(const char *name) {
    void *f = dlsym(lib, name);
    if (!f) { fprintf(stderr, "missing %s\n", name); exit(2); }
    return f;
}
#define FN(ret, name, ...) ret (*name)(__VA_ARGS__) = (ret (*)(__VA_ARGS__))sym(#name)
#define CHECK(cond) do { if (!(cond)) { fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); exit(1); } } while (0)

static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) { perror(path); exit(2); }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *s = malloc(n + 1);
    CHECK(fread(s, 1, n, f) == (size_t)n);
    s[n] = 0;
    fclose(f);
    return s;
}

/* The value of attribute `attr` in the first tag after `after` (copied into out). */
static int attribute(const char *xml, const char *after, const char *attr, char *out, size_t cap) {
    const char *p = strstr(xml, after);
    if (!p) return 0;
    char key[128];
    snprintf(key, sizeof key, " %s=\"", attr);
    const char *q = strstr(p, key);
    if (!q) return 0;
    q += strlen(key);
    size_t n = strcspn(q, "\"");
    if (n >= cap) return 0;
    memcpy(out, q, n);
    out[n] = 0;
    return 1;
}

static unsigned vr_of(const char *xml, const char *name) {
    char tag[256], v[32];
    snprintf(tag, sizeof tag, "name=\"%s\"", name);
    if (!attribute(xml, tag, "valueReference", v, sizeof v)) { fprintf(stderr, "no %s\n", name); exit(2); }
    return (unsigned)strtoul(v, NULL, 10);
}

int main(int argc, char **argv) {
    if (argc != 3) { fprintf(stderr, "usage: %s <unpacked-fmu-dir> <modelIdentifier>\n", argv[0]); return 2; }
    const char *dir = argv[1], *id = argv[2];
    char path[4096], uri[4096], guid[128];
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    char *xml = slurp(path);
    CHECK(attribute(xml, "<fmiModelDescription", "guid", guid, sizeof guid));
    snprintf(uri, sizeof uri, "file://%s/resources", dir);
    int plant = strcmp(id, "Animalopter") == 0;

    FN(comp_t, fmi2Instantiate, const char *, int, const char *, const char *, const callbacks_t *, int, int);
    FN(void, fmi2FreeInstance, comp_t);
    FN(status_t, fmi2SetDebugLogging, comp_t, int, size_t, const char *const *);
    FN(status_t, fmi2SetupExperiment, comp_t, int, double, double, int, double);
    FN(status_t, fmi2EnterInitializationMode, comp_t);
    FN(status_t, fmi2ExitInitializationMode, comp_t);
    FN(status_t, fmi2Terminate, comp_t);
    FN(status_t, fmi2Reset, comp_t);
    FN(status_t, fmi2GetReal, comp_t, const unsigned *, size_t, double *);
    FN(status_t, fmi2SetReal, comp_t, const unsigned *, size_t, const double *);
    FN(status_t, fmi2SetInteger, comp_t, const unsigned *, size_t, const int *);
    FN(status_t, fmi2GetString, comp_t, const unsigned *, size_t, const char **);
    FN(status_t, fmi2DoStep, comp_t, double, double, int);
    FN(status_t, fmi2GetRealStatus, comp_t, int, double *);
    FN(status_t, fmi2GetFMUstate, comp_t, void **);
    FN(status_t, fmi2SetFMUstate, comp_t, void *);
    FN(status_t, fmi2FreeFMUstate, comp_t, void **);
    FN(status_t, fmi2SerializedFMUstateSize, comp_t, void *, size_t *);
    FN(status_t, fmi2SerializeFMUstate, comp_t, void *, char *, size_t);
    FN(status_t, fmi2DeSerializeFMUstate, comp_t, const char *, size_t, void **);

    callbacks_t cb = {animalopter_test_logger, calloc, free, NULL, &log_env};
    /* A refused instantiation (wrong GUID) must log and return NULL. */
    CHECK(fmi2Instantiate("bad", 1, "{wrong}", uri, &cb, 0, 1) == NULL && errors_logged == 1);

    /* Every Real output's value reference. */
    unsigned outs[256];
    size_t nout = 0;
    for (const char *p = strstr(xml, "<ScalarVariable"); p && nout < 256; p = strstr(p + 1, "<ScalarVariable")) {
        const char *end = strchr(p, '>');
        char head[2048];
        size_t n = end - p < 2047 ? (size_t)(end - p) : 2047;
        memcpy(head, p, n);
        head[n] = 0;
        char v[32];
        if (strstr(head, "causality=\"output\"") && attribute(head, "<ScalarVariable", "valueReference", v, sizeof v)) {
            const char *body_end = strstr(p, "</ScalarVariable>");
            const char *real = strstr(p, "<Real");
            if (real && real < body_end) outs[nout++] = (unsigned)strtoul(v, NULL, 10);
        }
    }
    CHECK(nout > 0);
    double values[256];

    for (int round = 0; round < 2; round++) {
        comp_t c = fmi2Instantiate("valgrind", 1, guid, uri, &cb, 0, 1);
        CHECK(c != NULL);
        CHECK(fmi2SetDebugLogging(c, 1, 0, NULL) == 0);
        if (plant) {
            /* Cheap resolution under valgrind (it runs ~50x slower). */
            unsigned vr = vr_of(xml, "strip.count");
            int strips = 2;
            CHECK(fmi2SetInteger(c, &vr, 1, &strips) == 0);
            vr = vr_of(xml, "integrator.maxStepFraction");
            double f = 0.05;
            CHECK(fmi2SetReal(c, &vr, 1, &f) == 0);
        }
        CHECK(fmi2SetupExperiment(c, 0, 0, 0, 1, 10.0) == 0);
        CHECK(fmi2EnterInitializationMode(c) == 0);
        CHECK(fmi2GetReal(c, outs, nout, values) == 0);
        CHECK(fmi2ExitInitializationMode(c) == 0);
        double t = 0, h = 1e-3;
        void *s = NULL, *d = NULL;
        for (int k = 0; k < 20; k++, t += h) {
            CHECK(fmi2DoStep(c, t, h, 1) == 0);
            CHECK(fmi2GetReal(c, outs, nout, values) == 0);
            if (k == 5) CHECK(fmi2GetFMUstate(c, &s) == 0);
        }
        size_t n = 0;
        CHECK(fmi2SerializedFMUstateSize(c, s, &n) == 0 && n > 0);
        char *bytes = malloc(n);
        CHECK(fmi2SerializeFMUstate(c, s, bytes, n) == 0);
        CHECK(fmi2DeSerializeFMUstate(c, bytes, n / 2, &d) == 3 && d == NULL); /* truncated */
        CHECK(fmi2SetFMUstate(c, s) == 0);                                   /* out of Error */
        CHECK(fmi2DeSerializeFMUstate(c, bytes, n, &d) == 0);
        CHECK(fmi2SetFMUstate(c, d) == 0);
        t = 6 * h;
        CHECK(fmi2DoStep(c, t, h, 1) == 0);
        t += h;
        CHECK(fmi2GetFMUstate(c, &s) == 0); /* overwrite in place */
        free(bytes);
        CHECK(fmi2FreeFMUstate(c, &d) == 0 && d == NULL);
        const char *str;
        unsigned bad = 0xFFFFFFF0u;
        CHECK(fmi2GetString(c, &bad, 1, &str) == 3); /* unknown vr: Error state */
        CHECK(fmi2Reset(c) == 0);
        if (plant) {
            /* The dive: discarded within 2 s; the master reads the last good time and restores. */
            unsigned vr = vr_of(xml, "altitude0");
            double a = 0.02, th = -0.5;
            CHECK(fmi2SetReal(c, &vr, 1, &a) == 0);
            vr = vr_of(xml, "theta0");
            CHECK(fmi2SetReal(c, &vr, 1, &th) == 0);
            unsigned sc = vr_of(xml, "strip.count");
            int strips = 2;
            CHECK(fmi2SetInteger(c, &sc, 1, &strips) == 0);
        }
        CHECK(fmi2SetupExperiment(c, 0, 0, 0, 0, 0) == 0);
        CHECK(fmi2EnterInitializationMode(c) == 0);
        CHECK(fmi2ExitInitializationMode(c) == 0);
        t = 0;
        int st = 0;
        for (int k = 0; k < 50 && st == 0; k++) {
            CHECK(fmi2GetFMUstate(c, &s) == 0);
            st = fmi2DoStep(c, t, 1e-2, 1);
            if (st == 0) t += 1e-2;
        }
        if (plant) {
            double last = -1;
            CHECK(st == 2);
            CHECK(fmi2GetRealStatus(c, 2, &last) == 0 && last == t);
            CHECK(fmi2SetFMUstate(c, s) == 0);
            CHECK(fmi2DoStep(c, t, 1e-4, 1) == 0);
        }
        CHECK(fmi2Terminate(c) == 0);
        CHECK(fmi2FreeFMUstate(c, &s) == 0);
        fmi2FreeInstance(c);
    }
    free(xml);
    /* Not unloaded by default: the FMU's one-time statics (the variable table and GUID,
     * built on first use in a OnceLock and never dropped, as Rust statics are) would be
     * reported as "definitely lost" once the library's memory is unmapped, and their stacks
     * could not be symbolized. DRIVER_DLCLOSE=1 unloads (see docs/reliability.md). */
    if (getenv("DRIVER_DLCLOSE")) CHECK(dlclose(lib) == 0);
    printf("%s: full lifecycle twice, %zu outputs, %d errors logged (all expected)\n", id, nout, errors_logged);
    return 0;
}
