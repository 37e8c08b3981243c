/*
 * shim.c - the binary of a whole-system FMU (python -m orchestrator export-fmu), in front of
 * fmu-manipulation-toolbox 2.0's container runtime.
 *
 * The toolbox's runtime (its container.so) embeds the inner FMUs and steps them as
 * resources/container.txt says.  export-fmu ships it as binaries/linux64/container_runtime.so
 * and this shim as binaries/linux64/<modelIdentifier>.so: the host loads the shim, the shim
 * loads the runtime beside it (dladdr, dlopen RTLD_LOCAL, once per process) and forwards every
 * FMI 2.0 co-simulation call to it, with three changes:
 *   - fmi2DoStep: a step that does not start at the container's time or does not end on its
 *     grid t0 + k * (inner step of container.txt) is refused with fmi2Error and the reason
 *     logged; the runtime would answer fmi2OK with outputs of another time (shim_step.c);
 *   - fmi2SetupExperiment: the host's tolerance is not passed on (the runtime would use it as
 *     its time tolerance; shim_step.c);
 *   - log messages: the runtime gets the shim's logger, which escapes '#' as FMI 2.0 requires,
 *     gives the runtime's start-up banners fmi2OK and every message the category of its status
 *     (shim_log.c).
 * Everything else, values and statuses, is the runtime's, unchanged.  The shim never aborts or
 * exits the host: a failure to load the runtime or to read container.txt makes fmi2Instantiate
 * return NULL with the reason logged.  Plain C99 with libdl, no Python: it runs in any host.
 */
#define _GNU_SOURCE               /* dladdr */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "shim.h"
#include "uri.h"

#define EXPORT __attribute__((visibility("default")))

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static void *g_fn[R_COUNT];      /* the runtime's entries (all NULL until it is loaded) */
static int g_loaded;

#define AS_NAME(n) "fmi2" #n,
static const char *const g_names[R_COUNT] = { RUNTIME_FUNCS(AS_NAME) };

/* dlopen binaries/linux64/container_runtime.so beside this library; 0, or -1 with why. */
static int load_runtime(char *why, size_t cap)
{
    Dl_info info;
    char path[4200], *slash;
    void *h;
    int rc = 0;
    pthread_mutex_lock(&g_lock);
    if (!g_loaded) {
        if (!dladdr((void *)&load_runtime, &info) || !info.dli_fname
            || snprintf(path, sizeof path, "%s", info.dli_fname) >= (int)sizeof path
            || !(slash = strrchr(path, '/'))) {
            rc = -1, snprintf(why, cap, "cannot find the folder of the container's binary");
        } else if (snprintf(slash + 1, sizeof path - (size_t)(slash + 1 - path), RUNTIME_LIB)
                       >= (int)(sizeof path - (size_t)(slash + 1 - path))
                   || !(h = dlopen(path, RTLD_NOW | RTLD_LOCAL))) {
            rc = -1, snprintf(why, cap, "cannot load the container runtime %s: %s", path, dlerror());
        } else {
            for (int i = 0; i < R_COUNT; i++) g_fn[i] = dlsym(h, g_names[i]);
            g_loaded = 1;
        }
    }
    pthread_mutex_unlock(&g_lock);
    return rc;
}

Shim *shim_of(fmi2Component c)
{
    Shim *s = c;
    return (s && s->magic == SHIM_MAGIC) ? s : NULL;
}

void *runtime_fn(Shim *s, int i)
{
    if (!s) return NULL;
    if (!g_fn[i]) shim_log(s, fmi2Error, "container: %s is missing in the runtime", g_names[i]);
    return g_fn[i];
}

typedef fmi2Component (*instantiate_fn)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                        const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);

/* Decode the resource URI, read the inner step, load the runtime; 0, or -1 with why. */
static int prepare(fmi2String uri, double *step, char *why, size_t cap)
{
    char res[4096], reason[4400];
    const char *bad = NULL;
    if (shipfmu_uri_to_path(uri, res, sizeof res, &bad) != 0)
        return snprintf(why, cap, "fmuResourceLocation '%s': %s", uri ? uri : "(null)", bad), -1;
    if (read_inner_step(res, step, reason, sizeof reason) != 0 || load_runtime(reason, sizeof reason) != 0)
        return snprintf(why, cap, "%s", reason), -1;
    return 0;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String uri, const fmi2CallbackFunctions *cb,
                                     fmi2Boolean visible, fmi2Boolean logOn)
{
    char why[4500];
    double step;
    instantiate_fn fn;
    Shim *s;
    if (!cb || !cb->logger) return NULL;                /* nothing to log with */
    if (prepare(uri, &step, why, sizeof why) != 0)
        return host_message(cb, name, "container: fmi2Instantiate: %s", why), NULL;
    if (!(s = calloc(1, sizeof *s))) return host_message(cb, name, "container: out of memory"), NULL;
    s->magic = SHIM_MAGIC;
    s->host = *cb;
    s->step = step;
    snprintf(s->name, sizeof s->name, "%s", name ? name : "");
    shim_log_init(s, logOn);
    *(void **)&fn = g_fn[R_Instantiate];
    s->inner = fn ? fn(name, type, guid, uri, &s->mine, visible, logOn) : NULL;
    if (!s->inner) {             /* the runtime logged why through shim_logger */
        s->magic = 0;
        free(s);
        return NULL;
    }
    return s;
}

EXPORT void fmi2FreeInstance(fmi2Component c)
{
    Shim *s = shim_of(c);
    void (*fn)(fmi2Component);
    if (!s) return;
    *(void **)&fn = runtime_fn(s, R_FreeInstance);
    if (fn) fn(s->inner);        /* it logs while it frees: s stays valid until it returns */
    logfilter_free(&s->log);
    s->magic = 0;
    free(s);
}

EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    Shim *s = shim_of(c);
    fmi2Status (*fn)(fmi2Component), st;
    *(void **)&fn = runtime_fn(s, R_Reset);
    if (!fn) return fmi2Error;
    st = fn(s->inner);
    if (st <= fmi2Warning) s->t0 = 0.0, s->k = 0, s->broken = 0;
    return st;
}

/* The shim filters the runtime's fmi2OK messages by the categories; the runtime only needs on. */
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])
{
    Shim *s = shim_of(c);
    fmi2Status (*fn)(fmi2Component, fmi2Boolean, size_t, const fmi2String[]);
    *(void **)&fn = runtime_fn(s, R_SetDebugLogging);
    if (!fn) return fmi2Error;
    if (logfilter_set(&s->log, on, n, cat) != 0)
        return shim_log(s, fmi2Error, "container: fmi2SetDebugLogging: %zu categories but a NULL "
                        "array (or no memory)", n), fmi2Error;
    return fn(s->inner, on, 0, NULL);
}
