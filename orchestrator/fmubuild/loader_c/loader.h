/* loader.h - what the loader's files share (see loader.c for the design):
 *   loader.c        set-up, forwarding of the plain FMI calls, status inquiries
 *   loader_inst.c   fmi2Instantiate (argument checks) and fmi2FreeInstance
 *   loader_log.c    the logger trampoline in front of pythonfmu, fmi2SetDebugLogging
 *   logtext.c       '%' doubling and the loggingOn/category filter (shared with container_c/)
 *   loader_state.c  FMU states: registry, reuse, size checks, refused states
 *   loader_python.c paths and Python start-up
 *   pyinit_once.c   the process-wide lock around starting Python (all copies of the loader)
 *   uri.c           RFC 8089 file URIs
 * Everything here has hidden visibility (-fvisibility=hidden): only the fmi2 functions are
 * exported. */
#ifndef SHIPFMU_LOADER_H
#define SHIPFMU_LOADER_H
#include <stddef.h>
#include "fmi2_min.h"
#include "logtext.h"

#define PY_BUNDLE "python"   /* resources/python/: the bundled CPython of standalone FMUs */
#define INST_MAGIC 0x464d494cu   /* "FMIL": marks a live loader instance */

/* Every function of pythonfmu's library the loader calls, in one list: X(name). */
#define FMI2_FUNCS(X)                                                                   \
    X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate) X(FreeInstance) \
    X(SetupExperiment) X(EnterInitializationMode) X(ExitInitializationMode)             \
    X(Terminate) X(Reset) X(GetReal) X(GetInteger) X(GetBoolean) X(GetString)           \
    X(SetReal) X(SetInteger) X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate)   \
    X(FreeFMUstate) X(SerializedFMUstateSize) X(SerializeFMUstate)                      \
    X(DeSerializeFMUstate) X(GetDirectionalDerivative) X(SetRealInputDerivatives)      \
    X(GetRealOutputDerivatives) X(DoStep) X(CancelStep)

#define AS_ENUM(n) F_##n,
enum { FMI2_FUNCS(AS_ENUM) F_COUNT };

typedef struct State {           /* what the host gets as fmi2FMUstate */
    unsigned magic;
    struct State *next;          /* the instance's live states */
    fmi2FMUstate py;             /* pythonfmu's state (a Python object) */
} State;

typedef struct Inst {            /* what the host gets as fmi2Component */
    unsigned magic;
    struct Inst *next_live;      /* the registry of live instances (loader.c) */
    fmi2Component inner;         /* pythonfmu's component */
    fmi2CallbackFunctions host;  /* copy of the host's callbacks */
    fmi2CallbackFunctions mine;  /* given to pythonfmu: our logger, environment = this Inst */
    char name[256];
    char guid[128];
    int lost;                    /* pythonfmu answered fmi2Fatal: its Python instance is gone */
    LogFilter log;               /* the host's loggingOn and categories (debug messages only) */
    fmi2Status worst;            /* worst status the FMU logged during the current call */
    double last_ok;              /* fmi2LastSuccessfulTime */
    int terminated;              /* fmi2Terminated: the model refused a step (fmi2Discard) */
    State *states;
} Inst;

/* loader.c */
int fail(const char *fmt, ...);                    /* remember a set-up error */
int loader_setup(const char *resources);           /* once per process; 0 or -1 (reason: */
const char *loader_error(void);                    /*   this) */
void loader_warning(char *out, size_t cap);        /* a set-up warning, once; "" if none */
void *target(Inst *in, int i);                     /* pythonfmu's entry i, or NULL (logged) */
Inst *inst_of(fmi2Component c);                   /* c if it is a live instance, else NULL */
Inst *usable(fmi2Component c, const char *fn);     /* NULL (logged) if the call may not go on */
fmi2Status settle(Inst *in, fmi2Status st);        /* status the host gets */
void set_live(Inst *in, int live);                 /* enter (1) / leave (0) the registry */

/* loader_log.c */
void host_log(const fmi2CallbackFunctions *cb, const char *name, fmi2Status st,
              const char *fmt, ...);               /* always delivered; text passed as data */
void inst_log(Inst *in, fmi2Status st, const char *fmt, ...);
void log_init(Inst *in, fmi2Boolean logging_on);  /* in->mine, in->log */
void log_free(Inst *in);

/* loader_state.c */
void states_free(Inst *in);                        /* at fmi2FreeInstance */

/* loader_python.c */
int exists(const char *path);
int is_dir(const char *path);
int pathf(char *out, size_t cap, const char *fmt, ...);   /* snprintf, -1 if truncated */
int own_dir(char *out, size_t cap);                       /* folder of this loader's .so */
int use_bundled_python(const char *resources);            /* mode (b) */
int init_host_python(int (*is_init)(void));               /* mode (a), libpython not started */
int bind_state_api(void);                                 /* C API for state_refusal */
int state_refusal(fmi2FMUstate py, char *why, size_t cap); /* 1 if py is a refusal (why) */
void python_flush_at_exit(void);                          /* flush our interpreter's stdio */

#endif
