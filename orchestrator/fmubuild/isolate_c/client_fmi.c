/*
 * client_fmi.c - the FMI 2.0 co-simulation API of an isolated FMU (binaries/linux64/<id>.so).
 *
 * Every call takes the instance's lock (calls on different instances run in parallel), encodes
 * its arguments into one request (ipc.h), waits for the reply of the instance's server process
 * (client.c) and decodes the results.  Strings returned by the model (fmi2GetString,
 * fmi2GetStringStatus) point into the reply buffer, valid until the next call on the instance,
 * as FMI 2.0 requires.  FMU states and the calls not offered: client_state.c.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>
#include "client.h"

typedef const fmi2ValueReference cvr;

/* ------------------------------------------------------------ helpers */

/* Lock a live instance and start request `op`; NULL (reason logged) if it cannot be used.
 * The owner check comes before the lock: in a forked child the lock may be held for ever. */
Inst *call_begin(fmi2Component c, int op)
{
    Inst *in = live_find(c);
    if (!in || !owned_here(in, op)) return NULL;
    pthread_mutex_lock(&in->lock);
    if (in->dead || in->pending) {
        ilog(in, fmi2Error, "shipfmu: fmi2%s refused: %s", op_name(op),
             in->dead ? in->why : "a shipfmu_doStepAsync is in progress (shipfmu_doStepWait first)");
        pthread_mutex_unlock(&in->lock);
        return NULL;
    }
    buf_start(&in->tx, K_REQ, op);
    in->rep = (Rd){ NULL, 0, 0, 1 };            /* no reply yet */
    return in;
}

fmi2Status call_end(Inst *in, fmi2Status st)
{
    pthread_mutex_unlock(&in->lock);
    return st;
}

/* The whole call for requests whose reply is just a status. */
#define SIMPLE(name, op, params, puts)                        \
    EXPORT fmi2Status fmi2##name params                       \
    {                                                         \
        Inst *in = call_begin(c, op);                              \
        if (!in) return fmi2Error;                            \
        puts;                                                 \
        return call_end(in, roundtrip(in, op, in->timeout_ms));                \
    }

static void put_vrs(Inst *in, cvr vr[], size_t n)
{
    put_u32(&in->tx, (uint32_t)n);
    put(&in->tx, vr, n * sizeof *vr);
}

/* ------------------------------------------------------------ no instance needed */

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

/* ------------------------------------------------------------ instance lifetime */

/* binaries/linux64 (this library's folder) and the model identifier (its file name). */
static int own_location(char *dir, size_t cap, char *id, size_t idcap)
{
    Dl_info info;
    const char *slash, *dot;
    if (!dladdr((void *)&own_location, &info) || !info.dli_fname) return -1;
    slash = strrchr(info.dli_fname, '/');
    if (!slash || (size_t)(slash - info.dli_fname) >= cap) return -1;
    memcpy(dir, info.dli_fname, (size_t)(slash - info.dli_fname));
    dir[slash - info.dli_fname] = '\0';
    dot = strrchr(slash + 1, '.');
    if (!dot || (size_t)(dot - slash - 1) >= idcap) return -1;
    memcpy(id, slash + 1, (size_t)(dot - slash - 1));
    id[dot - slash - 1] = '\0';
    return 0;
}

/* Free a client instance that never became (or is no longer) usable. */
static void discard(Inst *in)
{
    stop_server(in);
    if (in->magic == INST_MAGIC) pthread_mutex_destroy(&in->lock);
    in->magic = 0;
    free(in);
}

/* The folder of the server and the model's in-process binary into dir: this library's own, or
 * else the FMU's binaries/linux64 beside its resources (a host may load a copy of this library
 * from somewhere else). */
static void server_dir(char *dir, size_t cap, const char *res)
{
    char probe[PATH_CAP];
    if (snprintf(probe, sizeof probe, "%s/shipfmu_server", dir) < (int)sizeof probe &&
        access(probe, R_OK) == 0)
        return;
    if (snprintf(probe, sizeof probe, "%s/../binaries/linux64", res) < (int)sizeof probe &&
        strlen(probe) < cap)
        strcpy(dir, probe);
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String uri, const fmi2CallbackFunctions *cb,
                                     fmi2Boolean visible, fmi2Boolean log_on)
{
    char dir[PATH_CAP], id[256], res[PATH_CAP], fileuri[PATH_CAP + 8];
    Inst *in = calloc(1, sizeof *in);
    if (!in) return NULL;
    if (cb) in->cb = *cb;
    snprintf(in->name, sizeof in->name, "%s", name ? name : "");
    in->ch.fd = in->out_fd = -1;
    in->owner = this_process();
    in->timeout_ms = env_timeout_ms();
    if (own_location(dir, sizeof dir, id, sizeof id) != 0) {
        ilog(in, fmi2Error, "shipfmu: fmi2Instantiate: cannot find this library's own folder");
        return free(in), NULL;
    }
    if (check_instantiate(in, dir, name, type, guid, uri, cb, res, sizeof res) != 0)
        return free(in), NULL;
    /* pythonfmu takes the path after "file://" literally: hand it the decoded path. */
    snprintf(fileuri, sizeof fileuri, "file://%s", res);
    server_dir(dir, sizeof dir, res);
    if (start_server(in, dir, id) != 0) {
        ilog(in, fmi2Error, "shipfmu: cannot start the model process: %s", in->why);
        return discard(in), NULL;
    }
    pthread_mutex_init(&in->lock, NULL);
    in->magic = INST_MAGIC;
    buf_start(&in->tx, K_REQ, OP_INSTANTIATE);
    put_str(&in->tx, in->name);
    put_i32(&in->tx, type);
    put_str(&in->tx, guid);
    put_str(&in->tx, fileuri);
    put_i32(&in->tx, visible);
    put_i32(&in->tx, log_on);
    if (roundtrip(in, OP_INSTANTIATE, in->timeout_ms) > fmi2Warning) {
        if (!in->dead) ilog(in, fmi2Error, "shipfmu: fmi2Instantiate failed in the model process");
        return discard(in), NULL;
    }
    live_add(in);
    return in;
}

/* In a forked child: drop this process's copy of a parent's instance (its descriptors and
 * mapping are copies; the parent's model process and the parent are not touched). */
static void forget(Inst *in)
{
    if (in->ch.fd >= 0) close(in->ch.fd);
    if (in->out_fd >= 0) close(in->out_fd);
    if (in->shm) munmap(in->shm, SHM_SIZE);
    chan_free(&in->ch);
    free(in->tx.p);
    free(in->rx);
    free(in);
}

EXPORT void fmi2FreeInstance(fmi2Component c)
{
    Inst *in = live_find(c);
    if (!in) return;
    live_remove(in);
    if (in->owner != this_process()) { forget(in); return; }
    pthread_mutex_lock(&in->lock);
    if (in->pending && !in->dead) await_reply(in, in->pending, 10000);   /* its reply first */
    in->pending = 0;
    stop_server(in);
    free_states(in);
    in->magic = 0;
    pthread_mutex_unlock(&in->lock);
    pthread_mutex_destroy(&in->lock);
    free(in);
}

/* ------------------------------------------------------------ status-only calls */

SIMPLE(SetupExperiment, OP_SETUP, (fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0,
                                   fmi2Boolean sd, fmi2Real t1),
       (put_i32(&in->tx, td), put_f64(&in->tx, tol), put_f64(&in->tx, t0), put_i32(&in->tx, sd),
        put_f64(&in->tx, t1)))
SIMPLE(EnterInitializationMode, OP_ENTER_INIT, (fmi2Component c), (void)0)
SIMPLE(ExitInitializationMode, OP_EXIT_INIT, (fmi2Component c), (void)0)
SIMPLE(Terminate, OP_TERMINATE, (fmi2Component c), (void)0)
SIMPLE(Reset, OP_RESET, (fmi2Component c), (void)0)
SIMPLE(CancelStep, OP_CANCEL_STEP, (fmi2Component c), (void)0)
SIMPLE(DoStep, OP_DO_STEP, (fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean np),
       (put_f64(&in->tx, t), put_f64(&in->tx, h), put_i32(&in->tx, np)))
SIMPLE(SetDebugLogging, OP_DEBUG_LOGGING, (fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]),
       { put_i32(&in->tx, on); put_u32(&in->tx, cat ? (uint32_t)n : 0);
         for (size_t i = 0; cat && i < n; i++) put_str(&in->tx, cat[i]); })
SIMPLE(SetReal, OP_SET_REAL, (fmi2Component c, cvr vr[], size_t n, const fmi2Real v[]),
       (put_vrs(in, vr, n), put(&in->tx, v, n * sizeof *v)))
SIMPLE(SetInteger, OP_SET_INTEGER, (fmi2Component c, cvr vr[], size_t n, const fmi2Integer v[]),
       (put_vrs(in, vr, n), put(&in->tx, v, n * sizeof *v)))
SIMPLE(SetBoolean, OP_SET_BOOLEAN, (fmi2Component c, cvr vr[], size_t n, const fmi2Boolean v[]),
       (put_vrs(in, vr, n), put(&in->tx, v, n * sizeof *v)))
SIMPLE(SetString, OP_SET_STRING, (fmi2Component c, cvr vr[], size_t n, const fmi2String v[]),
       { put_vrs(in, vr, n); for (size_t i = 0; i < n; i++) put_str(&in->tx, v[i]); })

/* ------------------------------------------------------------ values back */

#define GETV(name, op, T, GET)                                                          \
    EXPORT fmi2Status fmi2##name(fmi2Component c, cvr vr[], size_t n, T v[])            \
    {                                                                                   \
        Inst *in = call_begin(c, op);                                                        \
        fmi2Status st;                                                                  \
        if (!in) return fmi2Error;                                                      \
        put_vrs(in, vr, n);                                                             \
        st = roundtrip(in, op, in->timeout_ms);                                                     \
        for (size_t i = 0; !in->dead && i < n; i++) v[i] = GET(&in->rep);               \
        return call_end(in, in->dead || in->rep.bad ? fmi2Error : st);                       \
    }
GETV(GetReal, OP_GET_REAL, fmi2Real, get_f64)
GETV(GetInteger, OP_GET_INTEGER, fmi2Integer, get_i32)
GETV(GetBoolean, OP_GET_BOOLEAN, fmi2Boolean, get_i32)
GETV(GetString, OP_GET_STRING, fmi2String, get_str)   /* into the reply buffer: see top */

#define GETS(name, op, T, GET)                                                          \
    EXPORT fmi2Status fmi2##name(fmi2Component c, const fmi2StatusKind k, T *v)         \
    {                                                                                   \
        Inst *in = call_begin(c, op);                                                        \
        fmi2Status st;                                                                  \
        if (!in) return fmi2Error;                                                      \
        put_i32(&in->tx, k);                                                            \
        st = roundtrip(in, op, in->timeout_ms);                                                     \
        if (!in->dead && v) *v = (T)GET(&in->rep);                                      \
        return call_end(in, in->dead || in->rep.bad ? fmi2Error : st);                       \
    }
GETS(GetStatus, OP_GET_STATUS, fmi2Status, get_i32)
GETS(GetRealStatus, OP_GET_REAL_STATUS, fmi2Real, get_f64)
GETS(GetIntegerStatus, OP_GET_INTEGER_STATUS, fmi2Integer, get_i32)
GETS(GetBooleanStatus, OP_GET_BOOLEAN_STATUS, fmi2Boolean, get_i32)
GETS(GetStringStatus, OP_GET_STRING_STATUS, fmi2String, get_str)


/* ------------------------------------------------------------ asynchronous step (not FMI) */

/* shipfmu_doStepAsync posts an fmi2DoStep and returns at once (fmi2OK: posted); the model
 * process steps meanwhile, and shipfmu_doStepWait returns that step's status.  A host can so
 * start the steps of several instances before it waits for any (a Jacobi master).  Until the
 * wait, every other call on the instance is refused with fmi2Error. */
EXPORT fmi2Status shipfmu_doStepAsync(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean np)
{
    Inst *in = call_begin(c, OP_DO_STEP);
    if (!in) return fmi2Error;
    put_f64(&in->tx, t);
    put_f64(&in->tx, h);
    put_i32(&in->tx, np);
    if (post(in, OP_DO_STEP) != 0) return call_end(in, fmi2Error);
    in->pending = OP_DO_STEP;
    return call_end(in, fmi2OK);
}

EXPORT fmi2Status shipfmu_doStepWait(fmi2Component c)
{
    Inst *in = live_find(c);
    fmi2Status st = fmi2Error;
    if (!in || !owned_here(in, OP_DO_STEP)) return fmi2Error;
    pthread_mutex_lock(&in->lock);
    if (in->pending && !in->dead) st = await_reply(in, in->pending, in->timeout_ms);
    else ilog(in, fmi2Error, "shipfmu: shipfmu_doStepWait: %s",
              in->dead ? in->why : "no shipfmu_doStepAsync in progress");
    in->pending = 0;
    pthread_mutex_unlock(&in->lock);
    return st;
}
