/* shim_fwd.c - the FMI 2.0 calls the shim forwards to the toolbox runtime unchanged (the
 * instance's own component in, the runtime's status out; shim.c has the design). */
#include <stddef.h>
#include "shim.h"

#define EXPORT __attribute__((visibility("default")))
#define IN s->inner

/* Exported fmi2<name>(params) calling the runtime's fmi2<name>(args). */
#define FWD(name, params, args)                                  \
    EXPORT fmi2Status fmi2##name params                          \
    {                                                            \
        Shim *s = shim_of(c);                                    \
        fmi2Status(*fn) params;                                  \
        *(void **)&fn = runtime_fn(s, R_##name);                 \
        return fn ? fn args : fmi2Error;                         \
    }

typedef const fmi2ValueReference cvr_t;

FWD(EnterInitializationMode, (fmi2Component c), (IN))
FWD(ExitInitializationMode, (fmi2Component c), (IN))
FWD(Terminate, (fmi2Component c), (IN))
FWD(CancelStep, (fmi2Component c), (IN))
FWD(GetReal, (fmi2Component c, cvr_t vr[], size_t n, fmi2Real v[]), (IN, vr, n, v))
FWD(GetInteger, (fmi2Component c, cvr_t vr[], size_t n, fmi2Integer v[]), (IN, vr, n, v))
FWD(GetBoolean, (fmi2Component c, cvr_t vr[], size_t n, fmi2Boolean v[]), (IN, vr, n, v))
FWD(GetString, (fmi2Component c, cvr_t vr[], size_t n, fmi2String v[]), (IN, vr, n, v))
FWD(SetReal, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Real v[]), (IN, vr, n, v))
FWD(SetInteger, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer v[]), (IN, vr, n, v))
FWD(SetBoolean, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Boolean v[]), (IN, vr, n, v))
FWD(SetString, (fmi2Component c, cvr_t vr[], size_t n, const fmi2String v[]), (IN, vr, n, v))
FWD(GetFMUstate, (fmi2Component c, fmi2FMUstate *st), (IN, st))
FWD(SetFMUstate, (fmi2Component c, fmi2FMUstate st), (IN, st))
FWD(FreeFMUstate, (fmi2Component c, fmi2FMUstate *st), (IN, st))
FWD(SerializedFMUstateSize, (fmi2Component c, fmi2FMUstate st, size_t *size), (IN, st, size))
FWD(SerializeFMUstate, (fmi2Component c, fmi2FMUstate st, fmi2Byte b[], size_t size), (IN, st, b, size))
FWD(DeSerializeFMUstate, (fmi2Component c, const fmi2Byte b[], size_t size, fmi2FMUstate *st),
    (IN, b, size, st))
FWD(GetDirectionalDerivative, (fmi2Component c, cvr_t vu[], size_t nu, cvr_t vk[], size_t nk,
                               const fmi2Real dk[], fmi2Real du[]), (IN, vu, nu, vk, nk, dk, du))
FWD(SetRealInputDerivatives, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer o[],
                              const fmi2Real v[]), (IN, vr, n, o, v))
FWD(GetRealOutputDerivatives, (fmi2Component c, cvr_t vr[], size_t n, const fmi2Integer o[],
                               fmi2Real v[]), (IN, vr, n, o, v))
FWD(GetStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Status *v), (IN, k, v))
FWD(GetRealStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Real *v), (IN, k, v))
FWD(GetIntegerStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Integer *v), (IN, k, v))
FWD(GetBooleanStatus, (fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v), (IN, k, v))
FWD(GetStringStatus, (fmi2Component c, const fmi2StatusKind k, fmi2String *v), (IN, k, v))

/* Asked before any instance exists: the runtime is not loaded then, and the answers are fixed. */
EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
