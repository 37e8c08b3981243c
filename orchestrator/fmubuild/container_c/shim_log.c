/*
 * shim_log.c - the logger the toolbox runtime is given instead of the host's.
 *
 * What fmu-manipulation-toolbox 2.0's runtime (container.so) does with messages, measured:
 *   - its own messages and the inner FMUs' (prefixed "<fmu file name>: ") reach the host as
 *     ("%s", text), with the status they were logged at and the category "Info" for fmi2OK,
 *     "Error" for every other status (warnings included);
 *   - every fmi2Instantiate logs three start-up banners whatever happens: "FMUContainer 'V2.0'"
 *     and "Container use SEQUENTIAL mode." (or "... PARALLEL mode with MONO thread.") at
 *     fmi2Warning, and "Solver configure...." at fmi2Error (it only announces the set-up of the
 *     model-exchange solver, which a container of co-simulation FMUs does not use);
 *   - texts such as "FMU#0: loading 'Hull.so' ..." carry a bare '#', which FMI 2.0 reserves in
 *     logger messages for variable references (#r12#; "##" is a literal '#').
 *
 * What reaches the host instead:
 *   - the text with every '#' doubled: none of the runtime's or the inner FMUs' texts is meant as
 *     a reference to a variable of the container (an inner FMU's #r12# would name ITS value
 *     reference 12, another variable at the container's level), so every '#' is literal;
 *   - the banners above at fmi2OK: a message is informational exactly when its WHOLE text is one
 *     of those banners (the version one: "FMUContainer '" + version + "'"). Nothing else is
 *     demoted: an inner FMU's messages start with its name, the runtime's failures have texts of
 *     their own, so a real error or warning keeps its status;
 *   - the category of the (new) status: "Info" (fmi2OK), "Warning", "Error" (fmi2Discard and
 *     worse), the categories the container's modelDescription.xml declares;
 *   - messages at fmi2OK only with loggingOn and a category the host chose (fmi2SetDebugLogging;
 *     logtext.c); warnings and errors always.  The text goes as ("%s", text), as the runtime
 *     passes it: a printf-style host prints it exactly.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "shim.h"

#define TEXT_MAX 4096            /* the runtime's own buffer size */

static const char *const BANNERS[] = {
    "Solver configure....",
    "Container use SEQUENTIAL mode.",
    "Container use PARALLEL mode with MONO thread.",
    "Container use PARALLEL mode with MULTI thread",
    NULL,
};

/* 1 if text is one of the runtime's start-up banners (see the top of this file). */
static int informational(const char *text)
{
    static const char version[] = "FMUContainer '";
    size_t n = strlen(text), v = sizeof version - 1;
    if (n > v + 1 && !strncmp(text, version, v) && text[n - 1] == '\''
        && !memchr(text + v, '\'', n - v - 1) && !strpbrk(text + v, " \n"))
        return 1;
    for (int i = 0; BANNERS[i]; i++)
        if (!strcmp(text, BANNERS[i])) return 1;
    return 0;
}

static const char *category_of(fmi2Status st)
{
    return st == fmi2OK ? "Info" : st == fmi2Warning ? "Warning" : "Error";
}

/* text to cb's logger with every '#' doubled, as ("%s", text). */
static void deliver(const fmi2CallbackFunctions *cb, const char *name, fmi2Status st, const char *text)
{
    char esc[2 * TEXT_MAX + 1];
    if (!cb || !cb->logger) return;
    shipfmu_escape(text, '#', esc, sizeof esc);
    cb->logger(cb->componentEnvironment, name ? name : "", st, category_of(st), "%s", esc);
}

static void shim_deliver(Shim *s, fmi2Status st, const char *text)
{
    if (informational(text)) st = fmi2OK;
    if (logfilter_wants(&s->log, st, category_of(st))) deliver(&s->host, s->name, st, text);
}

/* The logger the runtime calls: `fmt` with its arguments is the text (FMI 2.0: printf-like). */
static void shim_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                        fmi2String cat, fmi2String fmt, ...)
{
    Shim *s = env;
    char text[TEXT_MAX];
    va_list ap;
    (void)name;                  /* ours (Shim.name) is the one the host gave */
    (void)cat;                   /* replaced by the category of the status */
    if (!s || s->magic != SHIM_MAGIC) return;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt ? fmt : "", ap);
    va_end(ap);
    shim_deliver(s, st, text);
}

void shim_log(Shim *s, fmi2Status st, const char *fmt, ...)
{
    char text[TEXT_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (logfilter_wants(&s->log, st, category_of(st))) deliver(&s->host, s->name, st, text);
}

/* A refusal of fmi2Instantiate, before there is an instance (always delivered). */
void host_message(const fmi2CallbackFunctions *cb, const char *name, const char *fmt, ...)
{
    char text[TEXT_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    deliver(cb, name, fmi2Error, text);
}

void shim_log_init(Shim *s, fmi2Boolean logging_on)
{
    s->mine = s->host;
    s->mine.logger = shim_logger;
    s->mine.componentEnvironment = s;
    s->log.on = logging_on == fmi2True;
}
