/* A C host that misuses the thermoflex FMU's handles, linked through include/thermoflex.h.
 *
 * Build and run (from the repository root, after `cargo build` and
 * `cargo run --example make_test_fmu -- /tmp/t.fmu --unpack /tmp/t`):
 *
 *   cc -std=c99 -Wall -Wextra -Werror -Iinclude examples/c/misuse.c -Ltarget/debug -lthermoflex \
 *      -Wl,-rpath,$PWD/target/debug -o target/fmi_c_misuse
 *   valgrind --error-exitcode=1 target/fmi_c_misuse /tmp/t
 *
 * Through both the FMI 2 and the FMI 3 functions it frees an instance twice, calls a getter
 * and other functions on the freed handle and on a foreign pointer (a stack variable), and
 * checks that each such call returns the error status; meanwhile a second instance keeps
 * working. It does the same with a freed FMU state. The library must refuse all of it
 * without reading the memory behind those pointers: under valgrind the run must be clean.
 * Exit status 0 only if every check passes.
 */
#include "thermoflex.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                    fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    printf("  [%s %s status %d] ", name, category, status);
    va_start(args, message);
    vprintf(message, args);
    va_end(args);
    printf("\n");
}

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    printf("  [fmi3 %s status %d] %s\n", category, status, message);
}

static void check(int ok, const char *what) {
    printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) failures++;
}

/* The value of the first `attr="..."` in the file at `path`, into out. */
static int attribute(const char *path, const char *attr, char *out, size_t n) {
    char buf[4096], key[64];
    const char *q, *e;
    size_t len;
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    len = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[len] = '\0';
    snprintf(key, sizeof key, " %s=\"", attr);
    q = strstr(buf, key);
    if (!q) return 0;
    q += strlen(key);
    e = strchr(q, '"');
    if (!e || (size_t)(e - q) >= n) return 0;
    memcpy(out, q, (size_t)(e - q));
    out[e - q] = '\0';
    return 1;
}

/* FMI 2: `dir` is an unpacked FMI 2 FMU. */
static void fmi2_misuse(const char *dir) {
    char path[4096], uri[4200], guid[128];
    fmi2CallbackFunctions callbacks = {logger2, NULL, NULL, NULL, NULL};
    fmi2ValueReference vr = 0; /* R[1], the first state */
    fmi2Real value = -1.0;
    fmi2Component a, b;
    fmi2FMUstate state = NULL, stale;
    long long foreign[64] = {0}, copy[64];

    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    if (!attribute(path, "guid", guid, sizeof guid)) { check(0, "read the guid"); return; }
    snprintf(uri, sizeof uri, "file://%s/resources", dir);
    a = fmi2Instantiate("a", fmi2ModelExchange, guid, uri, &callbacks, fmi2False, fmi2False);
    b = fmi2Instantiate("b", fmi2ModelExchange, guid, uri, &callbacks, fmi2False, fmi2False);
    check(a != NULL && b != NULL, "fmi2Instantiate twice");
    if (!a || !b) return;
    fmi2SetupExperiment(b, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(b);
    fmi2ExitInitializationMode(b);

    fmi2FreeInstance(a);
    fmi2FreeInstance(a); /* double free: refused, nothing read */
    check(fmi2GetReal(a, &vr, 1, &value) == fmi2Error && value == -1.0, "fmi2GetReal on a freed instance: fmi2Error");
    check(fmi2Reset(a) == fmi2Error, "fmi2Reset on a freed instance: fmi2Error");
    check(fmi2EnterInitializationMode(a) == fmi2Error, "fmi2EnterInitializationMode on a freed instance: fmi2Error");

    memcpy(copy, foreign, sizeof foreign);
    check(fmi2GetReal((fmi2Component)foreign, &vr, 1, &value) == fmi2Error, "fmi2GetReal on a foreign pointer: fmi2Error");
    check(fmi2Terminate((fmi2Component)foreign) == fmi2Error, "fmi2Terminate on a foreign pointer: fmi2Error");
    fmi2FreeInstance((fmi2Component)foreign);
    check(memcmp(copy, foreign, sizeof foreign) == 0, "the foreign memory is untouched");

    check(fmi2GetReal(b, &vr, 1, &value) == fmi2OK && value == 0.0, "the other instance still works");
    check(fmi2GetFMUstate(b, &state) == fmi2OK && state != NULL, "fmi2GetFMUstate");
    stale = state;
    check(fmi2FreeFMUstate(b, &state) == fmi2OK && state == NULL, "fmi2FreeFMUstate");
    check(fmi2SetFMUstate(b, stale) == fmi2Error, "fmi2SetFMUstate with a freed state: fmi2Error");
    fmi2Reset(b);
    check(fmi2FreeFMUstate(b, &stale) == fmi2Error, "fmi2FreeFMUstate of a freed state (a copy of the pointer): fmi2Error");
    fmi2FreeInstance(b);
}

/* FMI 3: `dir` is an unpacked FMI 3 FMU. */
static void fmi3_misuse(const char *dir) {
    char path[4096], res[4200], token[128];
    fmi3ValueReference vr = 0; /* R, the first state (an array of 3) */
    fmi3Float64 value[3] = {-1.0, -1.0, -1.0};
    fmi3Instance a;
    int foreign = 42;

    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    if (!attribute(path, "instantiationToken", token, sizeof token)) { check(0, "read the instantiation token"); return; }
    snprintf(res, sizeof res, "%s/resources", dir);
    a = fmi3InstantiateModelExchange("a3", token, res, false, false, NULL, logger3);
    check(a != NULL, "fmi3InstantiateModelExchange");
    if (!a) return;
    fmi3FreeInstance(a);
    fmi3FreeInstance(a);
    check(fmi3GetFloat64(a, &vr, 1, value, 3) == fmi3Error && value[0] == -1.0, "fmi3GetFloat64 on a freed instance: fmi3Error");
    check(fmi3Reset(a) == fmi3Error, "fmi3Reset on a freed instance: fmi3Error");
    check(fmi3GetFloat64((fmi3Instance)&foreign, &vr, 1, value, 3) == fmi3Error, "fmi3GetFloat64 on a foreign pointer: fmi3Error");
    fmi3FreeInstance((fmi3Instance)&foreign);
    check(foreign == 42, "the foreign int is untouched");
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s UNPACKED_FMI2_FMU_DIR UNPACKED_FMI3_FMU_DIR\n", argv[0]);
        return 2;
    }
    fmi2_misuse(argv[1]);
    fmi3_misuse(argv[2]);
    printf("%s\n", failures ? "FAILED" : "all checks passed");
    return failures ? 1 : 0;
}
