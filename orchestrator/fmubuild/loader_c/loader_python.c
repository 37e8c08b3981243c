/*
 * loader_python.c - the loader's paths and Python start-up (see loader.c for the whole design).
 *
 * Mode (b): no Python in the host process: load the CPython bundled under resources/python/,
 * initialise it isolated from the environment (PyConfig: home = the bundle, no PYTHONHOME,
 * PYTHONPATH or user site-packages), release the GIL.  Mode (a) with an uninitialised libpython
 * in the process (a C host linking it): initialise it here so that pythonfmu never owns it.
 * The decoder of serialized FMU states answers a refusal as a str (fmus/common/fmu_state.py):
 * state_refusal() tells one from a state and copies its text, for loader_state.c.
 * Python.h is used for types and struct layouts only; every function is resolved with dlsym.
 */
#include <Python.h>           /* first, as Python requires; defines _GNU_SOURCE */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "fmi2_min.h"
#include "loader.h"

/* Python we initialised ourselves (mode b); unused in mode a. */
static struct {
    int owned;
    PyThreadState *main_ts;
    PyThreadState *(*SaveThread)(void);
    PyGILState_STATE (*GILState_Ensure)(void);
    void (*GILState_Release)(PyGILState_STATE);
    int (*RunSimpleString)(const char *);
} g_py;

/* ---------------------------------------------------------------- paths */

int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* snprintf for paths: -1 if the result would not fit. */
int pathf(char *out, size_t cap, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(out, cap, fmt, ap);
    va_end(ap);
    return (n < 0 || (size_t)n >= cap) ? -1 : 0;
}

/* Directory holding this loader (binaries/linux64). */
int own_dir(char *out, size_t cap)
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

/* The bundle's folder into home: resources/python, or else the python folder two levels up
 * (an FMU inside a container FMU, unpacked to <container resources>/<k>/, shares the one bundle
 * of its container: <k>/resources/../../python).  0, or -1 if a path is too long. */
static int bundle_home(const char *resources, char *home, size_t cap)
{
    char lib[4096];
    if (pathf(home, cap, "%s/" PY_BUNDLE, resources) ||
        pathf(lib, sizeof lib, "%s/lib/libpython" PY_BUNDLE_VER ".so.1.0", home))
        return -1;
    if (exists(lib)) return 0;
    if (pathf(lib, sizeof lib, "%s/../../" PY_BUNDLE "/lib/libpython" PY_BUNDLE_VER ".so.1.0", resources))
        return -1;
    if (exists(lib)) return pathf(home, cap, "%s/../../" PY_BUNDLE, resources);
    return 0;                        /* neither: the caller reports the FMU's own folder */
}

/* Mode (b), under the lock of pyinit_once.c: load and start <bundle>/lib/libpythonX.Y.so.1.0. */
int use_bundled_python(const char *resources)
{
    char home[4096], lib[4096], probe[4096];
    void *h;
    if (bundle_home(resources, home, sizeof home) ||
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

/* Mode (a), under the lock of pyinit_once.c (no other loader starts Python meanwhile):
 * a libpython that nobody initialised yet (a C/C++ host linking it) is initialised here, signals
 * untouched, so that pythonfmu never owns it - pythonfmu would Py_Finalize it at exit, which
 * scipy does not survive (valgrind: invalid read in scipy._uarray during finalisation). */
int init_host_python(int (*is_init)(void))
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

/* At exit, when no instance is alive (nothing can hold the GIL): flush the stdio of an
 * interpreter this loader started.  It is deliberately NOT finalised: Py_FinalizeEx with some
 * extension modules loaded reads freed memory (seen with scipy under valgrind). */
void python_flush_at_exit(void)
{
    if (!g_py.owned) return;
    PyGILState_STATE st = g_py.GILState_Ensure();
    g_py.RunSimpleString("import sys\n"
                         "for f in (sys.stdout, sys.stderr):\n"
                         "    try: f.flush()\n"
                         "    except Exception: pass\n");
    g_py.GILState_Release(st);
    g_py.owned = 0;
}

/* ------------------------------------------------ refused FMU states */

static struct {
    PyGILState_STATE (*Ensure)(void);
    void (*Release)(PyGILState_STATE);
    const char *(*AsUTF8)(PyObject *);
    void (*ErrClear)(void);
} g_st;

/* After set-up, the process has the C API globally (host Python, or the bundle RTLD_GLOBAL). */
int bind_state_api(void)
{
    *(void **)&g_st.Ensure = dlsym(RTLD_DEFAULT, "PyGILState_Ensure");
    *(void **)&g_st.Release = dlsym(RTLD_DEFAULT, "PyGILState_Release");
    *(void **)&g_st.AsUTF8 = dlsym(RTLD_DEFAULT, "PyUnicode_AsUTF8");
    *(void **)&g_st.ErrClear = dlsym(RTLD_DEFAULT, "PyErr_Clear");
    if (!g_st.Ensure || !g_st.Release || !g_st.AsUTF8 || !g_st.ErrClear)
        return fail("the process's Python lacks PyGILState_Ensure or PyUnicode_AsUTF8");
    return 0;
}

/* 1 if pythonfmu's state object py is a str (a refusal): its text goes to why. */
int state_refusal(fmi2FMUstate py, char *why, size_t cap)
{
    PyObject *o = py;
    PyGILState_STATE gil;
    const char *text;
    if (!o) {
        snprintf(why, cap, "no state was decoded");
        return 1;
    }
    gil = g_st.Ensure();
    if (!PyUnicode_Check(o)) {       /* a type-flag test: no C API call */
        g_st.Release(gil);
        return 0;
    }
    text = g_st.AsUTF8(o);
    snprintf(why, cap, "%s", text ? text : "the bytes are not a valid FMU state");
    if (!text) g_st.ErrClear();
    g_st.Release(gil);
    return 1;
}
