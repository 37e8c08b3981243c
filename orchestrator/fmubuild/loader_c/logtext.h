/* logtext.h - what the project's FMU binaries share for messages to the host's FMI logger
 * (pure C99, no I/O; used by the loader, loader_log.c, and the container shim, container_c/):
 *   shipfmu_escape    double every occurrence of one character ('%' for a printf format,
 *                     '#' for FMI 2.0's variable references, where "##" is a literal '#')
 *   LogFilter         the host's loggingOn and fmi2SetDebugLogging categories: which messages
 *                     below fmi2Warning reach the host (errors and warnings always do) */
#ifndef SHIPFMU_LOGTEXT_H
#define SHIPFMU_LOGTEXT_H
#include <stddef.h>
#include "fmi2_min.h"

/* text with every c doubled, into out[cap] (NUL-terminated, cut at a character boundary of the
 * doubling if it does not fit); returns the length the whole result needs (without the NUL),
 * so out holds it all when that is < cap.  2 * strlen(text) + 1 is always enough. */
size_t shipfmu_escape(const char *text, char c, char *out, size_t cap);

typedef struct {
    int on;          /* loggingOn (fmi2Instantiate, then fmi2SetDebugLogging) */
    size_t n;        /* categories of the last fmi2SetDebugLogging (0: all) */
    char **cat;
} LogFilter;

/* fmi2SetDebugLogging(on, n, cat): 0, or -1 (n > 0 with a NULL array, or no memory). */
int logfilter_set(LogFilter *f, fmi2Boolean on, size_t n, const fmi2String cat[]);
void logfilter_free(LogFilter *f);
/* 1 if a message of status st and category cat reaches the host. */
int logfilter_wants(const LogFilter *f, fmi2Status st, const char *cat);

#endif
