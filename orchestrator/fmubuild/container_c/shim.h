/* shim.h - what the container shim's files share (design: shim.c):
 *   shim.c       loading the toolbox runtime, fmi2Instantiate / FreeInstance / Reset /
 *                SetupExperiment / SetDebugLogging, plain forwarding of the other calls
 *   shim_log.c   the logger put in front of the host's: '#' escaped, start-up banners informational
 *   shim_step.c  the inner step read from resources/container.txt, the check in fmi2DoStep
 * Shared with the FMU loader (orchestrator/fmubuild/loader_c/): fmi2_min.h, uri.c (RFC 8089
 * file URIs), logtext.c ('#' doubling, the loggingOn/category filter).  Only fmi2 functions are
 * exported (-fvisibility=hidden). */
#ifndef SHIPFMU_SHIM_H
#define SHIPFMU_SHIM_H
#include <stddef.h>
#include "fmi2_min.h"
#include "logtext.h"

#define RUNTIME_LIB "container_runtime.so"   /* the toolbox's container.so, beside the shim */
#define CONTAINER_TXT "container.txt"        /* in the container's resources folder */
#define SHIM_MAGIC 0x53484d43u               /* "SHMC": marks a live shim instance */

/* Every function of the runtime the shim calls: X(name) for fmi2<name>. */
#define RUNTIME_FUNCS(X)                                                                      \
    X(SetDebugLogging) X(Instantiate) X(FreeInstance) X(SetupExperiment)                      \
    X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate)                         \
    X(Reset) X(GetReal) X(GetInteger) X(GetBoolean) X(GetString) X(SetReal) X(SetInteger)     \
    X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate) X(FreeFMUstate)                  \
    X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)                     \
    X(GetDirectionalDerivative) X(SetRealInputDerivatives) X(GetRealOutputDerivatives)        \
    X(DoStep) X(CancelStep) X(GetStatus) X(GetRealStatus) X(GetIntegerStatus)                 \
    X(GetBooleanStatus) X(GetStringStatus)

#define AS_ENUM(n) R_##n,
enum { RUNTIME_FUNCS(AS_ENUM) R_COUNT };

typedef struct {                 /* what the host gets as fmi2Component */
    unsigned magic;
    fmi2Component inner;         /* the runtime's component */
    fmi2CallbackFunctions host;  /* copy of the host's callbacks */
    fmi2CallbackFunctions mine;  /* given to the runtime: shim_logger, environment = this */
    char name[256];
    LogFilter log;               /* the host's loggingOn and categories */
    double step;                 /* the inner step of container.txt [s] */
    double t0;                   /* startTime of fmi2SetupExperiment */
    long long k;                 /* inner steps taken since t0: the container is at t0 + k step */
    int broken;                  /* the runtime failed a step: no further step is taken */
} Shim;

/* shim.c */
void *runtime_fn(Shim *s, int i);               /* the runtime's entry i, or NULL (logged) */
Shim *shim_of(fmi2Component c);                 /* NULL unless c is a live shim instance */

/* shim_log.c */
void shim_log(Shim *s, fmi2Status st, const char *fmt, ...);   /* a message of the shim's own */
void host_message(const fmi2CallbackFunctions *cb, const char *name, const char *fmt, ...);
void shim_log_init(Shim *s, fmi2Boolean logging_on);           /* s->mine, s->log */

/* shim_step.c */
int read_inner_step(const char *resources, double *step, char *why, size_t cap);  /* 0 or -1 */

#endif
