/* A C host for the thermoflex FMU, linked against the library through include/thermoflex.h.
 *
 * Build and run (from the repository root, after `cargo build` and
 * `cargo run --example make_test_fmu -- /tmp/t.fmu --unpack /tmp/t`, which packages the
 * default scene's rod):
 *
 *   cc -std=c99 -Wall -Wextra -Werror -Iinclude examples/c/main.c -Ltarget/debug -lthermoflex \
 *      -Wl,-rpath,$PWD/target/debug -lm -o target/fmi_c_example
 *   target/fmi_c_example /tmp/t
 *
 * It instantiates the model from the unpacked FMU directory (resource location URI),
 * integrates the free rod translating at V0 along x with its own explicit RK4 loop through
 * the Model Exchange functions (SetTime / SetContinuousStates / GetDerivatives) and checks
 * it against the closed form x = x0 + V0 t; through Co-Simulation (DoStep) it heats the hot
 * band by 100 K and checks that the rod lengthens, by less than the whole rod heated
 * uniformly would (alpha L 100 K); it checks that a bad call returns fmi2Error, and exits 0
 * only if every check passes.
 */
#include "thermoflex.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define V0 1.0
#define T_HOT (293.15 + 100.0)
#define UNIFORM_BOUND (1.2e-5 * 0.3 * 100.0)
#define NX_MAX 64

static int failures = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    printf("  [%s %s status %d] ", name, category, status);
    va_start(args, message);
    vprintf(message, args);
    va_end(args);
    printf("\n");
}

static void check(int ok, const char *what) {
    printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) failures++;
}

/* Read the whole file into a NUL-terminated buffer. */
static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) { free(buf); buf = NULL; }
    if (buf) buf[n] = '\0';
    fclose(f);
    return buf;
}

/* Copy the value of attribute `attr` that follows `after` in the XML into out. */
static int attribute_after(const char *xml, const char *after, const char *attr, char *out, size_t n) {
    const char *p = strstr(xml, after), *q, *e;
    char key[64];
    if (!p) return 0;
    snprintf(key, sizeof key, "%s=\"", attr);
    q = strstr(p, key);
    if (!q) return 0;
    q += strlen(key);
    e = strchr(q, '"');
    if (!e || (size_t)(e - q) >= n) return 0;
    memcpy(out, q, (size_t)(e - q));
    out[e - q] = '\0';
    return 1;
}

static int value_reference(const char *xml, const char *name, fmi2ValueReference *vr) {
    char key[128], value[32];
    snprintf(key, sizeof key, "name=\"%s\"", name);
    if (!attribute_after(xml, key, "valueReference", value, sizeof value)) return 0;
    *vr = (fmi2ValueReference)strtoul(value, NULL, 10);
    return 1;
}

int main(int argc, char **argv) {
    char path[4096], uri[4200], guid[128];
    char *xml;
    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2ValueReference vr_x, vr_v0, vr_hot, vr_el, vr_bad = 999999;
    fmi2Component me, cs;
    fmi2EventInfo info;
    double x[NX_MAX], k[4][NX_MAX], xt[NX_MAX], px, px0 = 0.0, el = 0.0, el_prev = 0.0, t = 0.0, h = 0.01, err_me = 0.0;
    double t_hot = T_HOT;
    const char *p;
    size_t nx = 0, i;
    int grows = 1;
    int step, s;
    fmi2Boolean enter_event, terminate;

    if (argc != 2) {
        fprintf(stderr, "usage: %s UNPACKED_FMU_DIR\n", argv[0]);
        return 2;
    }
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    xml = read_file(path);
    if (!xml) { fprintf(stderr, "cannot read %s\n", path); return 2; }
    if (!attribute_after(xml, "<fmiModelDescription", "guid", guid, sizeof guid) ||
        !value_reference(xml, "marker[1].position[1]", &vr_x) ||
        !value_reference(xml, "R_dot0[1]", &vr_v0) ||
        !value_reference(xml, "patch.hot_band.temperature", &vr_hot) ||
        !value_reference(xml, "body.elongation", &vr_el)) {
        fprintf(stderr, "modelDescription.xml lacks the guid or a variable\n");
        return 2;
    }
    /* One `derivative=` attribute per continuous state. */
    for (p = strstr(xml, " derivative=\""); p; p = strstr(p + 1, " derivative=\"")) nx++;
    if (nx == 0 || nx > NX_MAX) { fprintf(stderr, "%zu states: not 1..%d\n", nx, NX_MAX); return 2; }
    snprintf(uri, sizeof uri, "file://%s/resources", argv[1]);
    printf("thermoflex %s, platform %s, guid %s\n", fmi2GetVersion(), fmi2GetTypesPlatform(), guid);

    /* Model Exchange: own RK4 loop. */
    me = fmi2Instantiate("c-me", fmi2ModelExchange, guid, uri, &callbacks, fmi2False, fmi2False);
    check(me != NULL, "fmi2Instantiate (Model Exchange)");
    if (!me) return 1;
    {
        double v0 = V0;
        check(fmi2SetupExperiment(me, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "fmi2SetupExperiment");
        check(fmi2SetReal(me, &vr_v0, 1, &v0) == fmi2OK, "set R_dot0[1]");
    }
    check(fmi2EnterInitializationMode(me) == fmi2OK, "fmi2EnterInitializationMode");
    check(fmi2ExitInitializationMode(me) == fmi2OK, "fmi2ExitInitializationMode");
    check(fmi2NewDiscreteStates(me, &info) == fmi2OK && !info.newDiscreteStatesNeeded, "fmi2NewDiscreteStates");
    check(fmi2EnterContinuousTimeMode(me) == fmi2OK, "fmi2EnterContinuousTimeMode");
    check(fmi2GetContinuousStates(me, x, nx) == fmi2OK, "fmi2GetContinuousStates");
    fmi2GetReal(me, &vr_x, 1, &px0);
    for (step = 0; step < 100; step++) {
        for (s = 0; s < 4; s++) {
            double c = s == 0 ? 0.0 : (s == 3 ? 1.0 : 0.5);
            for (i = 0; i < nx; i++) xt[i] = x[i] + (s == 0 ? 0.0 : c * h * k[s - 1][i]);
            fmi2SetTime(me, t + c * h);
            fmi2SetContinuousStates(me, xt, nx);
            if (fmi2GetDerivatives(me, k[s], nx) != fmi2OK) { check(0, "fmi2GetDerivatives"); return 1; }
        }
        for (i = 0; i < nx; i++) x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        t = (step + 1) * h;
        fmi2SetTime(me, t);
        fmi2SetContinuousStates(me, x, nx);
        fmi2CompletedIntegratorStep(me, fmi2True, &enter_event, &terminate);
        fmi2GetReal(me, &vr_x, 1, &px);
        err_me = fmax(err_me, fabs(px - (px0 + V0 * t)));
    }
    printf("ME RK4, h = %g, %zu states: t = %g, marker 1 x = %.15g (closed form %.15g), max |error| = %.3g m\n", h, nx, t, px, px0 + V0 * t, err_me);
    /* A rigid translation is a straight line, which RK4 integrates exactly: only round-off remains. */
    check(err_me < 1e-12, "free translation (ME, RK4) matches the closed form to 1e-12 m");
    check(fmi2GetReal(me, &vr_bad, 1, &px) == fmi2Error, "unknown value reference gives fmi2Error");
    check(fmi2Reset(me) == fmi2OK, "fmi2Reset after the error");
    fmi2FreeInstance(me);

    /* Co-Simulation: the FMU's own implicit integrator. */
    cs = fmi2Instantiate("c-cs", fmi2CoSimulation, guid, uri, &callbacks, fmi2False, fmi2False);
    check(cs != NULL, "fmi2Instantiate (Co-Simulation)");
    if (!cs) return 1;
    fmi2SetupExperiment(cs, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(cs);
    fmi2ExitInitializationMode(cs);
    check(fmi2SetReal(cs, &vr_hot, 1, &t_hot) == fmi2OK, "set patch.hot_band.temperature");
    for (step = 0; step < 10; step++) {
        t = step * 0.005;
        if (fmi2DoStep(cs, t, 0.005, fmi2True) != fmi2OK) { check(0, "fmi2DoStep"); return 1; }
        fmi2GetReal(cs, &vr_el, 1, &el);
        if (!(el > el_prev)) grows = 0;
        el_prev = el;
    }
    printf("CS SDIRK2, hot band at %g K: t = 0.05 s, elongation = %.6g m (uniform bound %.3g m)\n", T_HOT, el, UNIFORM_BOUND);
    check(grows && el > 0.0 && el < UNIFORM_BOUND, "heated rod lengthens (CS), below the uniform-heating bound");
    check(fmi2Terminate(cs) == fmi2OK, "fmi2Terminate");
    fmi2FreeInstance(cs);
    free(xml);
    printf("%s\n", failures ? "FAILED" : "all checks passed");
    return failures ? 1 : 0;
}
