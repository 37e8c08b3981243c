/*
 * stephost.c - C test host for whole-system (container) FMUs: steps of chosen sizes, every log
 * message printed with its status and category (no Python in it; tests/integration/
 * test_export_fmu_steps.py compiles and runs it).
 *
 * usage: stephost FMU_DIR N STEPS VRS [SETS [TOL]]
 *   FMU_DIR  unzipped FMU (modelIdentifier and guid read from its modelDescription.xml)
 *   N        number of fmi2DoStep calls, from t = 0
 *   STEPS    "h1,h2,...": the step sizes, used in turn (t += h after each step, as fmpy does)
 *   VRS      "vr,vr,...": real value references printed after each step
 *   SETS     "vr=value,...": real inputs set in initialization mode ("nan" allowed), or "-"
 *   TOL      if given: fmi2SetupExperiment(toleranceDefined = true, tolerance = TOL)
 * Debug logging is on (loggingOn = true, fmi2SetDebugLogging(all categories)).
 * Output, one line each:
 *   "log STATUS CATEGORY|MESSAGE"  every logger call; MESSAGE formatted as a printf format
 *                                  with the call's arguments (FMI 2.0: the message is a format)
 *   "raw FORMAT"                   the format itself, before that (to check '#' escaping)
 *   "step T H STATUS v1 v2 ..."    after each fmi2DoStep (T = its end), values %.17g
 * The run stops after a step whose status is fmi2Error or worse.  Exit status 0 when every call
 * before the steps succeeded (whatever the steps returned), 1 otherwise, 2 usage.
 */
#define _XOPEN_SOURCE 700     /* realpath, strtok_r */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2_min.h"

typedef fmi2Status (*C1)(fmi2Component);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                   fmi2String cat, fmi2String msg, ...)
{
    char text[8192];
    va_list ap;
    (void)env;
    (void)name;
    va_start(ap, msg);
    vsnprintf(text, sizeof text, msg ? msg : "", ap);
    va_end(ap);
    for (char *p = text; *p; p++) if (*p == '\n') *p = ' ';    /* one line per message */
    printf("raw %s\nlog %d %s|%s\n", msg ? msg : "", (int)st, cat ? cat : "", text);
}

static int attr(const char *xml, const char *key, char *out, size_t cap)
{
    char pat[64];
    const char *p, *q;
    snprintf(pat, sizeof pat, " %s=\"", key);
    if (!(p = strstr(xml, pat)) || !(q = strchr(p += strlen(pat), '"'))) return -1;
    if ((size_t)(q - p) >= cap) return -1;
    memcpy(out, p, (size_t)(q - p));
    out[q - p] = '\0';
    return 0;
}

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf = f ? calloc(1, 1 << 20) : NULL;
    if (buf && fread(buf, 1, (1 << 20) - 1, f) == 0) buf[0] = '\0';
    if (f) fclose(f);
    return buf;
}

static void *fn(void *lib, const char *name)
{
    void *f = dlsym(lib, name);
    if (!f) fprintf(stderr, "stephost: %s missing\n", name), exit(1);
    return f;
}

/* dlopen the FMU's binary and instantiate it; exits 1 on failure. */
static fmi2Component instantiate(const char *fmu_dir, void **lib)
{
    static const fmi2CallbackFunctions cb = { logger, calloc, free, NULL, NULL };
    char dir[4096], path[4400], id[256], guid[256], uri[4200], *xml;
    fmi2Component c;
    if (!realpath(fmu_dir, dir)) fprintf(stderr, "stephost: no %s\n", fmu_dir), exit(1);
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    if (!(xml = read_file(path)) || attr(xml, "modelIdentifier", id, sizeof id)
        || attr(xml, "guid", guid, sizeof guid)) fprintf(stderr, "stephost: bad %s\n", path), exit(1);
    free(xml);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    snprintf(uri, sizeof uri, "file://%s/resources", dir);
    if (!(*lib = dlopen(path, RTLD_NOW | RTLD_LOCAL))) fprintf(stderr, "%s\n", dlerror()), exit(1);
    c = ((fmi2Component(*)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                           fmi2Boolean, fmi2Boolean))fn(*lib, "fmi2Instantiate"))(
        "stephost", fmi2CoSimulation, guid, uri, &cb, fmi2False, fmi2True);
    if (!c) printf("instantiate NULL\n"), exit(1);
    return c;
}

static int parse_list(char *s, double *out, int cap)
{
    int n = 0;
    char *save = NULL;
    for (char *t = strtok_r(s, ",", &save); t && n < cap; t = strtok_r(NULL, ",", &save)) out[n++] = atof(t);
    return n;
}

static int set_inputs(void *lib, fmi2Component c, char *sets)
{
    char *save = NULL;
    for (char *s = strcmp(sets, "-") ? strtok_r(sets, ",", &save) : NULL; s; s = strtok_r(NULL, ",", &save)) {
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(s, NULL, 10);
        fmi2Real v = strtod(strchr(s, '=') ? strchr(s, '=') + 1 : "0", NULL);
        if (((fmi2Status(*)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *))fn(
                lib, "fmi2SetReal"))(c, &vr, 1, &v) > fmi2Warning) return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    double steps[64], vrs_d[64], t = 0.0, tol = argc > 6 ? atof(argv[6]) : 0.0;
    fmi2ValueReference vrs[64];
    fmi2Real v[64];
    int n, ns, nv;
    void *lib;
    fmi2Component c;
    if (argc < 5) return fprintf(stderr, "usage: stephost FMU_DIR N STEPS VRS [SETS [TOL]]\n"), 2;
    n = atoi(argv[2]);
    ns = parse_list(argv[3], steps, 64);
    nv = parse_list(argv[4], vrs_d, 64);
    for (int i = 0; i < nv; i++) vrs[i] = (fmi2ValueReference)vrs_d[i];
    c = instantiate(argv[1], &lib);
    ((fmi2Status(*)(fmi2Component, fmi2Boolean, size_t, const fmi2String *))fn(lib, "fmi2SetDebugLogging"))(
        c, fmi2True, 0, NULL);
    if (((fmi2Status(*)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real))fn(
            lib, "fmi2SetupExperiment"))(c, argc > 6, tol, 0.0, fmi2False, 0.0) > fmi2Warning
        || ((C1)fn(lib, "fmi2EnterInitializationMode"))(c) > fmi2Warning
        || (argc > 5 && set_inputs(lib, c, argv[5]))
        || ((C1)fn(lib, "fmi2ExitInitializationMode"))(c) > fmi2Warning) return printf("init failed\n"), 1;
    for (int k = 0; k < n && ns > 0; k++) {
        double h = steps[k % ns];
        fmi2Status st = ((DoStep)fn(lib, "fmi2DoStep"))(c, t, h, fmi2True);
        t += h;
        printf("step %.17g %.17g %d", t, h, (int)st);
        if (st <= fmi2Warning && ((GetReal)fn(lib, "fmi2GetReal"))(c, vrs, (size_t)nv, v) <= fmi2Warning)
            for (int i = 0; i < nv; i++) printf(" %.17g", v[i]);
        printf("\n");
        if (st >= fmi2Error) break;
    }
    ((C1)fn(lib, "fmi2Terminate"))(c);
    ((void (*)(fmi2Component))fn(lib, "fmi2FreeInstance"))(c);
    printf("done\n");
    return 0;
}
