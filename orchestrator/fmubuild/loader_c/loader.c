/*
 * loader.c - FMI 2.0 co-simulation loader in front of pythonfmu's export library.
 *
 * Built as binaries/linux64/<modelIdentifier>.so of a pythonfmu FMU.  pythonfmu's
 * own library ships beside it as binaries/linux64/pythonfmu-export.so.
 *
 * fmi2Instantiate (first call) decides how Python is provided:
 *   (a) the process already has a Python C API (Py_IsInitialized resolves
 *       globally): just load pythonfmu's library and forward (if that Python
 *       is not initialised yet, initialise it here so pythonfmu never owns it);
 *   (b) otherwise, if the FMU carries resources/python/ (a bundled CPython),
 *       load that libpython RTLD_GLOBAL, initialise it isolated with PyConfig,
 *       release the GIL, then load pythonfmu's library;
 *   (c) otherwise log why and return NULL.  Never exit or abort the host.
 * That decision and the start of Python run under a process-wide lock shared by every loaded
 * copy of this loader (pyinit_once.c: each FMU has its own copy, whose mutex g_lock guards that
 * copy only), so FMUs first instantiated at once on several threads start Python exactly once.
 *
 * Exit-time fix: pythonfmu 0.7.0 keeps its interpreter state in a static
 * shared_ptr and resets it again from its ELF destructor, which runs after the
 * static's C++ destructor at exit() (use-after-free of the 128-byte control
 * block).  After loading pythonfmu we register an atexit handler; exit handlers
 * run LIFO, so ours runs before pythonfmu's static destructor, and it calls
 * pythonfmu's finalizePythonInterpreter(), leaving the static empty.  The
 * later destructor and ELF fini then see an empty shared_ptr.  The loader is
 * linked -z nodelete so the handler (and libpython) stay valid until exit.
 * The interpreter itself is never finalised (scipy does not survive it).
 *
 * What the loader checks and fixes in front of pythonfmu 0.7.0 (which would crash, abort or
 * misbehave on these): the resource URI (RFC 8089, uri.c), instance name, fmuType, GUID and
 * resources folder (loader_inst.c); the host logger gets every message as data, errors and
 * warnings whatever loggingOn says (loader_log.c); FMU states are tracked per instance
 * (loader_state.c); a call whose FMU logged a Discard or an Error returns at least that
 * (settle below: the status and the log agree, wherever the binary sits); fmi2LastSuccessfulTime
 * and fmi2Terminated are answered here.
 *
 * Python.h is used for types/struct layouts only (PyConfig, PyStatus...);
 * every C API function is resolved with dlsym, nothing links to libpython.
 */
#include <Python.h>           /* first, as Python requires; defines _GNU_SOURCE */
#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2_min.h"
#include "loader.h"
#include "pyinit_once.h"

#define EXPORT __attribute__((visibility("default")))
#define PFMU_LIB "pythonfmu-export.so"

/* ---------------------------------------------------------------- state */

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static int g_state;              /* 0 = not tried, 1 = ready, -1 = failed (sticky) */
static char g_error[1024];       /* reason for g_state == -1 */
static char g_warning[768];      /* a set-up warning not logged yet (loader_warning) */
static void *g_fn[F_COUNT];      /* pythonfmu's entry points (NULL = missing) */
static void (*g_finalize)(void); /* pythonfmu's finalizePythonInterpreter */
static int g_live;               /* live instances (guarded by g_lock) */
static Inst *g_insts;            /* and their list, through next_live (guarded by g_lock) */

/* Remember a fatal set-up error (caller holds g_lock). */
int fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(g_error, sizeof g_error, fmt, ap);
    va_end(ap);
    g_state = -1;
    return -1;
}

const char *loader_error(void) { return g_error; }

/* The registry of live instances: a host's fmi2Component is looked up here by pointer value
 * before anything reads through it (a freed instance, another FMU's, garbage: NULL). */
void set_live(Inst *in, int live)
{
    pthread_mutex_lock(&g_lock);
    if (live) {
        in->next_live = g_insts;
        g_insts = in;
        g_live++;
    } else {
        for (Inst **p = &g_insts; *p; p = &(*p)->next_live)
            if (*p == in) { *p = in->next_live; g_live--; break; }
    }
    pthread_mutex_unlock(&g_lock);
}

/* --------------------------------------------------- pythonfmu's library */

/* Runs at exit() before pythonfmu's static destructors (LIFO, see top). */
static void at_exit(void)
{
    if (g_finalize) g_finalize();   /* pythonfmu's static shared_ptr -> empty */
    g_finalize = NULL;
    if (g_live == 0) python_flush_at_exit();
}

#define AS_NAME(n) "fmi2" #n,
static const char *const g_names[F_COUNT] = { FMI2_FUNCS(AS_NAME) };

/* dlopen pythonfmu's library (Py_* must already resolve) and bind entries. */
static int load_pythonfmu(const char *resources)
{
    char dir[4096], path[4096];
    void *h = NULL;
    int i;
    if (own_dir(dir, sizeof dir) == 0 && pathf(path, sizeof path, "%s/" PFMU_LIB, dir) == 0)
        h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {                       /* fallback: resources/pythonfmu-export.so */
        if (pathf(path, sizeof path, "%s/" PFMU_LIB, resources))
            return fail("resource path too long");
        if (!(h = dlopen(path, RTLD_NOW | RTLD_LOCAL)))
            return fail("dlopen(%s) failed: %s", path, dlerror());
    }
    for (i = 0; i < F_COUNT; i++) g_fn[i] = dlsym(h, g_names[i]);
    if (!g_fn[F_Instantiate]) return fail("%s has no fmi2Instantiate", path);
    *(void **)&g_finalize = dlsym(h, "finalizePythonInterpreter");
    if (atexit(at_exit) != 0) return fail("atexit() failed");
    return 0;
}

/* Use or start the process's Python (modes a and b) under the process-wide lock of
 * pyinit_once.c, which every loaded copy of this loader shares (g_lock guards this copy only);
 * 0 or -1.  A timeout of that lock is not sticky: the next fmi2Instantiate waits again. */
static int start_python(const char *resources)
{
    char why[512];
    int (*is_init)(void);
    int rc, fd = shipfmu_pyinit_lock(shipfmu_pyinit_timeout(), why, sizeof why);
    if (fd == PYINIT_TIMEOUT) {
        fail("%s", why);
        g_state = 0;                /* the reason is kept, the state is not */
        return -1;
    }
    if (fd == PYINIT_UNAVAILABLE)   /* no socket (seccomp?): this copy's g_lock only */
        snprintf(g_warning, sizeof g_warning, "no process-wide lock for starting Python (%s): "
                 "instantiate the first FMUs one at a time", why);
    /* Looked up under the lock: a bundled libpython loaded RTLD_GLOBAL by another copy counts. */
    *(void **)&is_init = dlsym(RTLD_DEFAULT, "Py_IsInitialized");
    rc = is_init ? init_host_python(is_init) : use_bundled_python(resources);
    shipfmu_pyinit_unlock(fd);      /* after the GIL was released (PyEval_SaveThread) */
    return rc;
}

/* One-time set-up, thread-safe; 0 or -1 (reason: loader_error()). */
int loader_setup(const char *resources)
{
    int rc = 0;
    pthread_mutex_lock(&g_lock);
    if (g_state == 0 && start_python(resources) == 0 && load_pythonfmu(resources) == 0
        && bind_state_api() == 0)
        g_state = 1;
    rc = g_state > 0 ? 0 : -1;
    pthread_mutex_unlock(&g_lock);
    return rc;
}

/* Take the set-up's warning (once: the caller logs it) into out; "" if there is none. */
void loader_warning(char *out, size_t cap)
{
    pthread_mutex_lock(&g_lock);
    snprintf(out, cap, "%s", g_warning);
    g_warning[0] = '\0';
    pthread_mutex_unlock(&g_lock);
}

/* ------------------------------------------------------------ forwarding */

Inst *inst_of(fmi2Component c)
{
    Inst *in;
    pthread_mutex_lock(&g_lock);
    for (in = g_insts; in && (void *)in != c; in = in->next_live) {}
    pthread_mutex_unlock(&g_lock);
    return in;
}

/* pythonfmu's entry i, or NULL after logging why through the instance. */
void *target(Inst *in, int i)
{
    if (!in) return NULL;
    if (!g_fn[i]) inst_log(in, fmi2Error, "%s is not provided by pythonfmu's library", g_names[i]);
    return g_fn[i];
}

#define IN in->inner

/* The status the host gets: at least the worst Discard or Error the FMU logged during the call
 * (the model logs the reason of a forbidden call or a failed step at error level: the status
 * follows the log, wherever this binary sits); after fmi2Fatal the instance is marked lost
 * (pythonfmu released its Python object: nothing may reach it). */
fmi2Status settle(Inst *in, fmi2Status st)
{
    if (st < in->worst) st = in->worst;
    in->worst = fmi2OK;
    if (st == fmi2Fatal) in->lost = 1;
    return st;
}

/* The instance, or NULL (with a logged reason) if the call may not reach pythonfmu. */
Inst *usable(fmi2Component c, const char *fn)
{
    Inst *in = inst_of(c);
    if (in && in->lost) {
        inst_log(in, fmi2Error, "fmi2%s: the instance was lost after an earlier fmi2Fatal; "
                 "only fmi2FreeInstance is allowed", fn);
        return NULL;
    }
    if (in) in->worst = fmi2OK;
    return in;
}

/* Exported fmi2<name>(params) calling pythonfmu's fmi2<name>(args). */
#define FWD(name, params, args)                                  \
    EXPORT fmi2Status fmi2##name params                          \
    {                                                            \
        Inst *in = usable(c, #name);                             \
        fmi2Status(*fn) params;                                  \
        *(void **)&fn = target(in, F_##name);                    \
        return fn ? settle(in, fn args) : fmi2Error;             \
    }

typedef const fmi2ValueReference cvr_t;

FWD(EnterInitializationMode, (fmi2Component c), (IN))
FWD(ExitInitializationMode, (fmi2Component c), (IN))
FWD(Terminate, (fmi2Component c), (IN))
FWD(GetReal, (fmi2Component c, cvr_t vr[], size_t n, fmi2Real v[]), (IN, vr, n, v))
FWD(GetInteger, (fmi2Component c, cvr_t vr[], size_t n, fmi2Integer v[]), (IN, vr, n, v))
FWD(GetBoolean, (fmi2Component c, cvr_t vr[], size_t n, fmi2Boolean v[]), (IN, vr, n, v))
FWD(GetString, (fmi2Component c, cvr_t vr[], size_t n, fmi2String v[]), (IN, vr, n, v))
FWD(SetReal, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Real v[]), (IN, vr, n, v))
FWD(SetInteger, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer v[]), (IN, vr, n, v))
FWD(SetBoolean, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Boolean v[]), (IN, vr, n, v))
FWD(SetString, (fmi2Component c, cvr_t vr[], size_t n, const fmi2String v[]), (IN, vr, n, v))
FWD(GetDirectionalDerivative, (fmi2Component c, cvr_t vu[], size_t nu, cvr_t vk[], size_t nk,
                               const fmi2Real dk[], fmi2Real du[]), (IN, vu, nu, vk, nk, dk, du))
FWD(SetRealInputDerivatives, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]),
    (IN, vr, n, o, v))
FWD(GetRealOutputDerivatives, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer o[], fmi2Real v[]),
    (IN, vr, n, o, v))
FWD(CancelStep, (fmi2Component c), (IN))

/* After fmi2Reset the instance is as instantiated: so are the status answers. */
EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    Inst *in = usable(c, "Reset");
    fmi2Status (*fn)(fmi2Component), st;
    *(void **)&fn = target(in, F_Reset);
    if (!fn) return fmi2Error;
    st = settle(in, fn(IN));
    if (st <= fmi2Warning) in->last_ok = 0.0, in->terminated = 0;
    return st;
}

/* Before the first fmi2Instantiate pythonfmu is not loaded: answer for it. */
EXPORT const char *fmi2GetTypesPlatform(void)
{
    const char *(*fn)(void);
    *(void **)&fn = g_fn[F_GetTypesPlatform];
    return fn ? fn() : "default";
}

EXPORT const char *fmi2GetVersion(void)
{
    const char *(*fn)(void);
    *(void **)&fn = g_fn[F_GetVersion];
    return fn ? fn() : "2.0";
}
