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
 * Python.h is used for types/struct layouts only (PyConfig, PyStatus...);
 * every C API function is resolved with dlsym, nothing links to libpython.
 */
#include <Python.h>           /* first, as Python requires; defines _GNU_SOURCE */
#include <dlfcn.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "fmi2_min.h"

#define EXPORT __attribute__((visibility("default")))
#define MAGIC 0x464d494cu    /* "FMIL": marks a live loader instance */
#define PFMU_LIB "pythonfmu-export.so"
#define PY_BUNDLE "python"   /* resources/python/ */

/* ---------------------------------------------------------------- state */

/* Every forwarded function, in one list: X(name). */
#define FMI2_FUNCS(X)                                                                   \
    X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate) X(FreeInstance) \
    X(SetupExperiment) X(EnterInitializationMode) X(ExitInitializationMode)             \
    X(Terminate) X(Reset) X(GetReal) X(GetInteger) X(GetBoolean) X(GetString)           \
    X(SetReal) X(SetInteger) X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate)   \
    X(FreeFMUstate) X(SerializedFMUstateSize) X(SerializeFMUstate)                      \
    X(DeSerializeFMUstate) X(GetDirectionalDerivative) X(SetRealInputDerivatives)      \
    X(GetRealOutputDerivatives) X(DoStep) X(CancelStep) X(GetStatus) X(GetRealStatus)   \
    X(GetIntegerStatus) X(GetBooleanStatus) X(GetStringStatus)

#define AS_ENUM(n) F_##n,
enum { FMI2_FUNCS(AS_ENUM) F_COUNT };

typedef struct {                 /* what the host gets as fmi2Component */
    unsigned magic;
    fmi2Component inner;         /* pythonfmu's component */
    fmi2CallbackFunctions cb;    /* copy of the host's callbacks */
    char name[128];
    int lost;                    /* pythonfmu answered fmi2Fatal: its Python instance is gone */
} Inst;

/* Set by the FMU's Python code (fmus/common/fmi_rules.py, through ctypes) during a call that
 * FMI 2.0 forbids: the call, answered fmi2OK or fmi2Discard by pythonfmu, returns fmi2Error.
 * Per thread, because hosts call different instances from different threads. */
static __thread int t_call_error;

EXPORT void shipfmu_flag_error(void)
{
    t_call_error = 1;
}

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static int g_state;              /* 0 = not tried, 1 = ready, -1 = failed (sticky) */
static char g_error[1024];       /* reason for g_state == -1 */
static void *g_fn[F_COUNT];      /* pythonfmu's entry points (NULL = missing) */
static void (*g_finalize)(void); /* pythonfmu's finalizePythonInterpreter */
static int g_live;               /* live instances (guarded by g_lock) */

/* Python we initialised ourselves (mode b); unused in mode a. */
static struct {
    int owned;
    PyThreadState *main_ts;
    PyThreadState *(*SaveThread)(void);
    PyGILState_STATE (*GILState_Ensure)(void);
    void (*GILState_Release)(PyGILState_STATE);
    int (*RunSimpleString)(const char *);
} g_py;

/* -------------------------------------------------------------- logging */

/* Log through the host's logger (if any); msg is passed as an argument. */
static void log_cb(const fmi2CallbackFunctions *cb, const char *name,
                   fmi2Status st, const char *fmt, ...)
{
    char msg[1536];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (cb && cb->logger)
        cb->logger(cb->componentEnvironment, name ? name : "", st,
                   st >= fmi2Error ? "logStatusError" : "logAll", "%s", msg);
}

/* Remember a fatal set-up error (caller holds g_lock). */
static int fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(g_error, sizeof g_error, fmt, ap);
    va_end(ap);
    g_state = -1;
    return -1;
}

/* ---------------------------------------------------------------- paths */

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* file:///a%20b/ , file:/a , file://localhost/a -> /a b ; 0 on success */
static int uri_to_path(const char *uri, char *out, size_t cap)
{
    size_t n = 0;
    if (!uri || strncmp(uri, "file:", 5) != 0) return -1;
    uri += 5;
    if (strncmp(uri, "//localhost/", 12) == 0) uri += 11;
    else if (strncmp(uri, "//", 2) == 0) uri += 2;
    if (*uri != '/') return -1;
    for (; *uri && n + 1 < cap; uri++) {
        int hi, lo;
        if (*uri == '%' && (hi = hexval(uri[1])) >= 0 && (lo = hexval(uri[2])) >= 0) {
            out[n++] = (char)(hi * 16 + lo);
            uri += 2;
        } else {
            out[n++] = *uri;
        }
    }
    if (*uri) return -1;                       /* too long */
    while (n > 1 && out[n - 1] == '/') n--;    /* drop trailing slashes */
    out[n] = '\0';
    return 0;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* snprintf for paths: -1 if the result would not fit. */
static int pathf(char *out, size_t cap, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(out, cap, fmt, ap);
    va_end(ap);
    return (n < 0 || (size_t)n >= cap) ? -1 : 0;
}

/* Directory holding this loader (binaries/linux64). */
static int own_dir(char *out, size_t cap)
{
    Dl_info info;
    char *slash;
    if (!dladdr((void *)&own_dir, &info) || !info.dli_fname) return -1;
    if (pathf(out, cap, "%s", info.dli_fname)) return -1;
    slash = strrchr(out, '/');
    if (!slash) return -1;
    *slash = '\0';
    return 0;
}

/* ------------------------------------------------ bundled CPython (b) */

#define STR2(x) #x
#define STR(x) STR2(x)
#define PY_BUNDLE_VER STR(PY_MAJOR_VERSION) "." STR(PY_MINOR_VERSION)   /* "3.11" */

/* The part of the C API used for start-up, resolved from the bundle. */
static struct {
    int (*IsInitialized)(void);
    void (*PreConfig_InitIsolatedConfig)(PyPreConfig *);
    PyStatus (*PreInitialize)(const PyPreConfig *);
    void (*Config_InitIsolatedConfig)(PyConfig *);
    PyStatus (*Config_SetBytesString)(PyConfig *, wchar_t **, const char *);
    PyStatus (*WideStringList_Append)(PyWideStringList *, const wchar_t *);
    PyStatus (*InitializeFromConfig)(const PyConfig *);
    void (*Config_Clear)(PyConfig *);
    int (*Status_Exception)(PyStatus);
    wchar_t *(*DecodeLocale)(const char *, size_t *);
    void (*Mem_RawFree)(void *);
} api;

static int py_resolve(void *h)
{
    static const struct { const char *name; void **slot; } tab[] = {
        { "Py_IsInitialized", (void **)&api.IsInitialized },
        { "PyPreConfig_InitIsolatedConfig", (void **)&api.PreConfig_InitIsolatedConfig },
        { "Py_PreInitialize", (void **)&api.PreInitialize },
        { "PyConfig_InitIsolatedConfig", (void **)&api.Config_InitIsolatedConfig },
        { "PyConfig_SetBytesString", (void **)&api.Config_SetBytesString },
        { "PyWideStringList_Append", (void **)&api.WideStringList_Append },
        { "Py_InitializeFromConfig", (void **)&api.InitializeFromConfig },
        { "PyConfig_Clear", (void **)&api.Config_Clear },
        { "PyStatus_Exception", (void **)&api.Status_Exception },
        { "Py_DecodeLocale", (void **)&api.DecodeLocale },
        { "PyMem_RawFree", (void **)&api.Mem_RawFree },
        { "PyEval_SaveThread", (void **)&g_py.SaveThread },
        { "PyGILState_Ensure", (void **)&g_py.GILState_Ensure },
        { "PyGILState_Release", (void **)&g_py.GILState_Release },
        { "PyRun_SimpleString", (void **)&g_py.RunSimpleString },
    };
    size_t i;
    for (i = 0; i < sizeof tab / sizeof *tab; i++)
        if (!(*tab[i].slot = dlsym(h, tab[i].name)))
            return fail("bundled libpython lacks %s", tab[i].name);
    return 0;
}

/* Report a failed PyStatus; never calls Py_ExitStatusException. */
static int py_failed(PyStatus st, const char *step)
{
    return fail("Python %s failed: %s%s%s", step, st.func ? st.func : "",
                st.func ? ": " : "", st.err_msg ? st.err_msg : "(no message)");
}

/* Append "<home>/<rel>" to sys.path (decoded as UTF-8: pre-init set utf8_mode). */
static int add_path(PyConfig *cfg, const char *home, const char *rel)
{
    char buf[4200];
    wchar_t *w;
    PyStatus st;
    if (pathf(buf, sizeof buf, "%s/%s", home, rel)) return fail("path too long");
    if (!(w = api.DecodeLocale(buf, NULL))) return fail("cannot decode path %s", buf);
    st = api.WideStringList_Append(&cfg->module_search_paths, w);
    api.Mem_RawFree(w);
    return api.Status_Exception(st) ? py_failed(st, "sys.path setup") : 0;
}

/* Fill an isolated PyConfig: home = bundle, explicit sys.path, no env vars. */
static int py_config(PyConfig *cfg, const char *home)
{
    static const char *rel[] = {
        "lib/python" PY_BUNDLE_VER, "lib/python" PY_BUNDLE_VER "/lib-dynload",
        "lib/python" PY_BUNDLE_VER "/site-packages" };
    size_t i;
    api.Config_InitIsolatedConfig(cfg);  /* isolated, use_environment=0, safe_path=1 */
    cfg->user_site_directory = 0;        /* (already so; stated for the reader) */
    cfg->install_signal_handlers = 0;    /* never steal the host's SIGINT */
    cfg->site_import = 0;                /* sys.path is set explicitly below */
    cfg->write_bytecode = 0;             /* never write __pycache__ into the FMU */
    cfg->pathconfig_warnings = 0;
    cfg->module_search_paths_set = 1;
    if (api.Status_Exception(api.Config_SetBytesString(cfg, &cfg->home, home)))
        return fail("cannot set PyConfig.home");
    if (api.Status_Exception(api.Config_SetBytesString(cfg, &cfg->program_name,
                                                       "python" PY_BUNDLE_VER)))
        return fail("cannot set PyConfig.program_name");
    for (i = 0; i < sizeof rel / sizeof *rel; i++)
        if (add_path(cfg, home, rel[i]) != 0) return -1;
    return 0;
}

/* Pre-initialise (UTF-8 mode, host locale untouched) and initialise. */
static int py_start(const char *home)
{
    PyPreConfig pc;
    PyConfig cfg;
    PyStatus st;
    api.PreConfig_InitIsolatedConfig(&pc);
    pc.utf8_mode = 1;               /* paths/stdio UTF-8 even under LANG=C / env -i */
    st = api.PreInitialize(&pc);
    if (api.Status_Exception(st)) return py_failed(st, "pre-initialisation");
    if (py_config(&cfg, home) != 0) { api.Config_Clear(&cfg); return -1; }
    st = api.InitializeFromConfig(&cfg);
    api.Config_Clear(&cfg);
    return api.Status_Exception(st) ? py_failed(st, "initialisation") : 0;
}

/* Check the bundle's libpython is the X.Y whose PyConfig layout we compiled. */
static int py_check_version(void *h)
{
    const unsigned long *ver = dlsym(h, "Py_Version");
    if (!ver) return fail("bundled libpython has no Py_Version (older than 3.11?)");
    if ((*ver >> 16) != ((unsigned long)PY_VERSION_HEX >> 16))
        return fail("bundled libpython is %lu.%lu, loader built for %s",
                    *ver >> 24, (*ver >> 16) & 0xff, PY_BUNDLE_VER);
    return 0;
}

/* Mode (b): load resources/python/lib/libpythonX.Y.so.1.0 and start it. */
static int use_bundled_python(const char *resources)
{
    char home[4096], lib[4096], probe[4096];
    void *h;
    if (pathf(home, sizeof home, "%s/" PY_BUNDLE, resources) ||
        pathf(lib, sizeof lib, "%s/lib/libpython" PY_BUNDLE_VER ".so.1.0", home) ||
        pathf(probe, sizeof probe, "%s/lib/python" PY_BUNDLE_VER "/encodings/__init__.py", home))
        return fail("resource path too long");
    if (!exists(lib))
        return fail("no Python in this process and no bundled Python at %s", lib);
    if (!exists(probe))
        return fail("bundled Python has no stdlib (%s missing)", probe);
    if (!(h = dlopen(lib, RTLD_NOW | RTLD_GLOBAL)))
        return fail("dlopen(%s) failed: %s", lib, dlerror());
    if (py_check_version(h) != 0 || py_resolve(h) != 0) return -1;
    if (api.IsInitialized()) return 0;  /* initialised meanwhile: share it */
    if (py_start(home) != 0) return -1;
    g_py.owned = 1;
    g_py.main_ts = g_py.SaveThread();   /* release the GIL; pythonfmu uses PyGILState */
    return 0;
}

/* --------------------------------------------------- pythonfmu's library */

/* Runs at exit() before pythonfmu's static destructors (LIFO, see top). */
static void at_exit(void)
{
    if (g_finalize) g_finalize();   /* pythonfmu's static shared_ptr -> empty */
    g_finalize = NULL;
    /* Our own interpreter is deliberately NOT finalised: Py_FinalizeEx with
     * scipy loaded reads freed memory (scipy._uarray, valgrind-proven, ~10%
     * segfaults).  Only flush Python's stdio, and only when no instance is
     * alive (nothing can be holding the GIL then). */
    if (g_py.owned && g_live == 0) {
        PyGILState_STATE st = g_py.GILState_Ensure();
        g_py.RunSimpleString("import sys\n"
                             "for f in (sys.stdout, sys.stderr):\n"
                             "    try: f.flush()\n"
                             "    except Exception: pass\n");
        g_py.GILState_Release(st);
        g_py.owned = 0;
    }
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

/* Mode (a) with a libpython that nobody initialised yet (a C/C++ host
 * linking it): initialise it here, signals untouched, so that pythonfmu never
 * owns it - pythonfmu would Py_Finalize it at exit, which scipy does not
 * survive (valgrind: invalid read in scipy._uarray during finalisation). */
static int init_host_python(int (*is_init)(void))
{
    void (*init_ex)(int);
    PyThreadState *(*save)(void);
    if (is_init()) return 0;
    *(void **)&init_ex = dlsym(RTLD_DEFAULT, "Py_InitializeEx");
    *(void **)&save = dlsym(RTLD_DEFAULT, "PyEval_SaveThread");
    if (!init_ex || !save) return fail("process libpython lacks Py_InitializeEx");
    init_ex(0);
    save();                         /* release the GIL, as in mode (b) */
    return 0;
}

/* One-time set-up (caller holds g_lock). */
static int setup(const char *resources)
{
    int (*is_init)(void);
    if (g_state) return g_state > 0 ? 0 : -1;
    *(void **)&is_init = dlsym(RTLD_DEFAULT, "Py_IsInitialized");
    if (is_init ? init_host_python(is_init) != 0 : use_bundled_python(resources) != 0)
        return -1;
    if (load_pythonfmu(resources) != 0) return -1;
    g_state = 1;
    return 0;
}

/* ------------------------------------------------------------ forwarding */

static Inst *inst_of(fmi2Component c)
{
    Inst *in = c;
    return (in && in->magic == MAGIC) ? in : NULL;
}

/* pythonfmu's entry i, or NULL after logging why through the instance. */
static void *target(Inst *in, int i)
{
    if (!in) return NULL;
    if (!g_fn[i])
        log_cb(&in->cb, in->name, fmi2Error,
               "%s is not provided by pythonfmu's library", g_names[i]);
    return g_fn[i];
}

#define IN in->inner

/* The status the host gets: fmi2Error if the FMU flagged the call as forbidden; after fmi2Fatal
 * the instance is marked lost (pythonfmu released its Python object: nothing may reach it). */
static fmi2Status settle(Inst *in, fmi2Status st)
{
    if (t_call_error && st < fmi2Error) st = fmi2Error;
    t_call_error = 0;
    if (st == fmi2Fatal) in->lost = 1;
    return st;
}

/* The instance, or NULL (with a logged reason) if the call may not reach pythonfmu. */
static Inst *usable(fmi2Component c, const char *fn)
{
    Inst *in = inst_of(c);
    if (in && in->lost) {
        log_cb(&in->cb, in->name, fmi2Error, "fmi2%s: the instance was lost after an earlier "
               "fmi2Fatal; only fmi2FreeInstance is allowed", fn);
        return NULL;
    }
    t_call_error = 0;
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

FWD(SetDebugLogging, (fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]), (IN, on, n, cat))
FWD(SetupExperiment, (fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1),
    (IN, tolDef, tol, t0, stopDef, t1))
FWD(EnterInitializationMode, (fmi2Component c), (IN))
FWD(ExitInitializationMode, (fmi2Component c), (IN))
FWD(Terminate, (fmi2Component c), (IN))
FWD(Reset, (fmi2Component c), (IN))
FWD(GetReal, (fmi2Component c, cvr_t vr[], size_t n, fmi2Real v[]), (IN, vr, n, v))
FWD(GetInteger, (fmi2Component c, cvr_t vr[], size_t n, fmi2Integer v[]), (IN, vr, n, v))
FWD(GetBoolean, (fmi2Component c, cvr_t vr[], size_t n, fmi2Boolean v[]), (IN, vr, n, v))
FWD(GetString, (fmi2Component c, cvr_t vr[], size_t n, fmi2String v[]), (IN, vr, n, v))
FWD(SetReal, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Real v[]), (IN, vr, n, v))
FWD(SetInteger, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer v[]), (IN, vr, n, v))
FWD(SetBoolean, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Boolean v[]), (IN, vr, n, v))
FWD(SetString, (fmi2Component c, cvr_t vr[], size_t n, const fmi2String v[]), (IN, vr, n, v))
FWD(GetFMUstate, (fmi2Component c, fmi2FMUstate *s), (IN, s))
FWD(SetFMUstate, (fmi2Component c, fmi2FMUstate s), (IN, s))
FWD(FreeFMUstate, (fmi2Component c, fmi2FMUstate *s), (IN, s))
FWD(SerializedFMUstateSize, (fmi2Component c, fmi2FMUstate s, size_t *size), (IN, s, size))
FWD(SerializeFMUstate, (fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t size), (IN, s, b, size))
FWD(DeSerializeFMUstate, (fmi2Component c, const fmi2Byte b[], size_t size, fmi2FMUstate *s), (IN, b, size, s))
FWD(GetDirectionalDerivative, (fmi2Component c, cvr_t vu[], size_t nu, cvr_t vk[], size_t nk,
                               const fmi2Real dk[], fmi2Real du[]), (IN, vu, nu, vk, nk, dk, du))
FWD(SetRealInputDerivatives, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]),
    (IN, vr, n, o, v))
FWD(GetRealOutputDerivatives, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer o[], fmi2Real v[]),
    (IN, vr, n, o, v))
FWD(DoStep, (fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior), (IN, t, h, noPrior))
FWD(CancelStep, (fmi2Component c), (IN))
FWD(GetStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Status *v), (IN, k, v))
FWD(GetRealStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Real *v), (IN, k, v))
FWD(GetIntegerStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Integer *v), (IN, k, v))
FWD(GetBooleanStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v), (IN, k, v))
FWD(GetStringStatus, (fmi2Component c, const fmi2StatusKind k, fmi2String *v), (IN, k, v))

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

/* Set up once, then wrap pythonfmu's component in an Inst. */
EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String resUri, const fmi2CallbackFunctions *cb,
                                     fmi2Boolean visible, fmi2Boolean logOn)
{
    fmi2Component (*fn)(fmi2String, fmi2Type, fmi2String, fmi2String,
                        const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    char res[4096];
    Inst *in;
    int ok;
    if (uri_to_path(resUri, res, sizeof res) != 0) {
        log_cb(cb, name, fmi2Error, "loader: cannot use fmuResourceLocation '%s'",
               resUri ? resUri : "(null)");
        return NULL;
    }
    pthread_mutex_lock(&g_lock);
    ok = setup(res) == 0;
    pthread_mutex_unlock(&g_lock);
    if (!ok) {
        log_cb(cb, name, fmi2Error, "loader: %s", g_error);
        return NULL;
    }
    if (!(in = calloc(1, sizeof *in))) return NULL;
    in->magic = MAGIC;
    if (cb) in->cb = *cb;
    snprintf(in->name, sizeof in->name, "%s", name ? name : "");
    *(void **)&fn = g_fn[F_Instantiate];
    in->inner = fn(name, type, guid, resUri, cb, visible, logOn);
    if (!in->inner) {               /* pythonfmu logs the exception only if logOn */
        log_cb(cb, name, fmi2Error, "loader: pythonfmu's fmi2Instantiate returned NULL "
               "(Python error while creating the slave; retry with loggingOn for details)");
        free(in);
        return NULL;
    }
    pthread_mutex_lock(&g_lock);
    g_live++;
    pthread_mutex_unlock(&g_lock);
    return in;
}

EXPORT void fmi2FreeInstance(fmi2Component c)
{
    Inst *in = inst_of(c);
    void (*fn)(fmi2Component);
    if (!in) return;
    *(void **)&fn = target(in, F_FreeInstance);
    /* After fmi2Fatal pythonfmu's component holds dangling Python pointers (it released them
     * without clearing them): freeing it would release them twice. It is left allocated. */
    if (fn && !in->lost) fn(in->inner);
    in->magic = 0;
    free(in);
    pthread_mutex_lock(&g_lock);
    g_live--;
    pthread_mutex_unlock(&g_lock);
}
