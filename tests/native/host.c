/*
 * host.c - minimal FMI 2.0 co-simulation host (no Python anywhere in it).
 *
 * usage: host FMU_DIR N STEP SETS [VR...]
 *   FMU_DIR  unzipped FMU; modelIdentifier and guid are read from its
 *            modelDescription.xml
 *   SETS     "vr=value,vr=value" real inputs set in initialization mode, or "-"
 *   VR...    real value references printed after N steps ("%d %.17g")
 */
#define _XOPEN_SOURCE 700     /* realpath */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2_min.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                   fmi2String cat, fmi2String msg, ...)
{
    va_list ap;
    (void)env;
    fprintf(stderr, "[log %s status=%d %s] ", name, (int)st, cat);
    va_start(ap, msg);                 /* msg is a printf format (FMI 2.0) */
    vfprintf(stderr, msg, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* Copy the value of attribute `key="..."` from the XML text (first match). */
static int xml_attr(const char *xml, const char *key, char *out, size_t cap)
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
    if (buf) fread(buf, 1, (1 << 20) - 1, f);
    if (f) fclose(f);
    return buf;
}

#define FN(name) void *name = dlsym(lib, #name); if (!name) return fail(#name)
static int fail(const char *what) { fprintf(stderr, "host: %s failed\n", what); return 1; }

int main(int argc, char **argv)
{
    char dir[4096], path[4400], id[256], guid[256], uri[4200], *xml;
    fmi2CallbackFunctions cb = { logger, calloc, free, NULL, NULL };
    void *lib, *c;
    int i, n;
    double t = 0.0, h;
    if (argc < 5) return fprintf(stderr, "usage: host FMU_DIR N STEP SETS [VR...]\n"), 2;
    if (!realpath(argv[1], dir)) return fail("realpath(FMU_DIR)");
    n = atoi(argv[2]);
    h = atof(argv[3]);
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    if (!(xml = read_file(path))) return fail("reading modelDescription.xml");
    if (xml_attr(xml, "modelIdentifier", id, sizeof id) || xml_attr(xml, "guid", guid, sizeof guid))
        return fail("parsing modelDescription.xml");
    free(xml);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    snprintf(uri, sizeof uri, "file://%s/resources", dir);
    if (!(lib = dlopen(path, RTLD_NOW | RTLD_LOCAL))) return fprintf(stderr, "%s\n", dlerror()), 1;
    FN(fmi2Instantiate); FN(fmi2SetupExperiment); FN(fmi2EnterInitializationMode);
    FN(fmi2ExitInitializationMode); FN(fmi2SetReal); FN(fmi2DoStep); FN(fmi2GetReal);
    FN(fmi2Terminate); FN(fmi2FreeInstance);
    c = ((fmi2Component(*)(fmi2String, fmi2Type, fmi2String, fmi2String,
                           const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean))
         fmi2Instantiate)("c1", fmi2CoSimulation, guid, uri, &cb, fmi2False, getenv("HOST_LOGGING") != NULL);
    if (!c) return fail("fmi2Instantiate");
    typedef fmi2Status (*C1)(fmi2Component);
    ((fmi2Status(*)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real))
     fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    if (((C1)fmi2EnterInitializationMode)(c) > fmi2Warning) return fail("enterInitializationMode");
    for (char *s = strcmp(argv[4], "-") ? strtok(argv[4], ",") : NULL; s; s = strtok(NULL, ",")) {
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(s, NULL, 10);
        fmi2Real v = atof(strchr(s, '=') ? strchr(s, '=') + 1 : "0");
        ((fmi2Status(*)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *))
         fmi2SetReal)(c, &vr, 1, &v);
    }
    if (((C1)fmi2ExitInitializationMode)(c) > fmi2Warning) return fail("exitInitializationMode");
    for (i = 0; i < n; i++, t += h)
        if (((fmi2Status(*)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean))fmi2DoStep)(
                c, t, h, fmi2True) > fmi2Warning) return fail("doStep");
    for (i = 5; i < argc; i++) {
        fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[i], NULL, 10);
        fmi2Real v = 0.0;
        if (((fmi2Status(*)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *))
             fmi2GetReal)(c, &vr, 1, &v) > fmi2Warning) return fail("getReal");
        printf("%u %.17g\n", vr, v);
    }
    ((C1)fmi2Terminate)(c);
    ((void (*)(fmi2Component))fmi2FreeInstance)(c);
    dlclose(lib);
    printf("done\n");
    return 0;
}
