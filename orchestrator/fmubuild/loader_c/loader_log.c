/*
 * loader_log.c - every message reaches the host's logger as data, never as a format.
 *
 * The FMI 2.0 logger is printf-like: its message argument is a format.  pythonfmu 0.7.0 passes
 * the FMU's text itself as that format, so a '%' in it (an instance name like "x%s%n", a path,
 * an exception) makes a printf-style host logger read arguments that were never passed.
 * pythonfmu is therefore given our own callbacks (Inst.mine): its logger is trampoline() below,
 * its componentEnvironment the Inst.  trampoline() doubles every '%' of the text and hands the
 * result to the host's logger as a format without conversions: a printf-style host prints the
 * text exactly, a host that shows the format as is (ctypes callbacks) sees "%%" for each '%'.
 * Every '#' is doubled first: FMI 2.0 reserves '#' in messages for variable references (#r12#),
 * "##" being a literal '#', and hosts that expand references warn about a bare one.
 *
 * Filtering is done here, not in pythonfmu (which is always told loggingOn = true): errors and
 * warnings always reach the host, whatever loggingOn says (a bare fmi2Error is useless);
 * messages below fmi2Warning follow the host's loggingOn and categories (fmi2SetDebugLogging).
 * The worst Discard or Error logged during a call is remembered (Inst.worst): settle() in
 * loader.c makes the call return at least that.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2_min.h"
#include "loader.h"

#define EXPORT __attribute__((visibility("default")))

static const char *default_category(fmi2Status st)
{
    static const char *const cat[] = { "logAll", "logStatusWarning", "logStatusDiscard",
                                       "logStatusError", "logStatusFatal", "logAll" };
    return (st >= fmi2OK && st <= fmi2Pending) ? cat[st] : "logAll";
}

/* Pass text to cb's logger with every '#' doubled (FMI 2.0 reserves '#' for variable
 * references such as #r12#; "##" is a literal '#') and then every '%' (the text becomes a format
 * with no conversion). */
static void deliver(const fmi2CallbackFunctions *cb, const char *name, fmi2Status st,
                    const char *cat, const char *text)
{
    char *hash, *esc;
    size_t n;
    if (!cb || !cb->logger) return;
    if (!text) text = "";
    n = 2 * strlen(text) + 1;
    hash = malloc(n);
    esc = malloc(2 * n);
    if (!hash || !esc) {
        free(hash);
        free(esc);
        cb->logger(cb->componentEnvironment, name ? name : "", st, default_category(st),
                   "(a log message was lost: out of memory)");
        return;
    }
    shipfmu_escape(text, '#', hash, n);
    shipfmu_escape(hash, '%', esc, 2 * n);
    cb->logger(cb->componentEnvironment, name ? name : "", st,
               (cat && *cat) ? cat : default_category(st), esc);
    free(hash);
    free(esc);
}

/* A loader message before an instance exists (always delivered: these are errors). */
void host_log(const fmi2CallbackFunctions *cb, const char *name, fmi2Status st,
              const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    deliver(cb, name, st, NULL, msg);
}

static void inst_deliver(Inst *in, fmi2Status st, const char *cat, const char *text)
{
    fmi2Status counted = st > fmi2Error ? fmi2Error : st;
    if (counted >= fmi2Discard && counted > in->worst) in->worst = counted;
    if (logfilter_wants(&in->log, st, cat)) deliver(&in->host, in->name, st, cat, text);
}

/* A loader message about an instance. */
void inst_log(Inst *in, fmi2Status st, const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    inst_deliver(in, st, NULL, msg);
}

/* The logger pythonfmu calls: `message` is the FMU's text (pythonfmu passes no arguments). */
static void trampoline(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                       fmi2String cat, fmi2String message, ...)
{
    Inst *in = env;
    (void)name;                  /* ours (Inst.name) is the one the host gave */
    if (in && in->magic == INST_MAGIC) inst_deliver(in, st, cat, message);
}

void log_init(Inst *in, fmi2Boolean logging_on)
{
    in->mine = in->host;
    in->mine.logger = trampoline;
    in->mine.componentEnvironment = in;
    in->log.on = logging_on == fmi2True;
}

void log_free(Inst *in) { logfilter_free(&in->log); }

/* Kept here, not forwarded: pythonfmu keeps logging everything to trampoline(). */
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                                      const fmi2String cat[])
{
    Inst *in = usable(c, "SetDebugLogging");
    if (!in) return fmi2Error;
    if (n > 0 && !cat) {
        inst_log(in, fmi2Error, "fmi2SetDebugLogging: %zu categories but a NULL array", n);
        return fmi2Error;
    }
    return logfilter_set(&in->log, on, n, cat) == 0 ? fmi2OK : fmi2Error;
}
