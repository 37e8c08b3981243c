/* logtext.c - message text and filter shared by the FMU binaries (see logtext.h). */
#define _POSIX_C_SOURCE 200809L   /* strdup */
#include <stdlib.h>
#include <string.h>
#include "logtext.h"

size_t shipfmu_escape(const char *text, char c, char *out, size_t cap)
{
    size_t need = 0, w = 0, i;
    int full = 0;                      /* once a character does not fit, nothing more is written */
    if (!text) text = "";
    for (i = 0; text[i]; i++) {
        size_t k = text[i] == c ? 2 : 1;
        if (!full && out && w + k < cap) {
            out[w++] = text[i];
            if (k == 2) out[w++] = c;
        } else {
            full = 1;
        }
        need += k;
    }
    if (out && cap) out[w] = '\0';
    return need;
}

void logfilter_free(LogFilter *f)
{
    size_t i;
    for (i = 0; i < f->n; i++) free(f->cat[i]);
    free(f->cat);
    f->cat = NULL;
    f->n = 0;
}

int logfilter_set(LogFilter *f, fmi2Boolean on, size_t n, const fmi2String cat[])
{
    size_t i;
    if (n > 0 && !cat) return -1;
    logfilter_free(f);
    f->on = on == fmi2True;
    if (n > 0 && !(f->cat = calloc(n, sizeof *f->cat))) return -1;
    for (i = 0; i < n; i++) {
        if (!cat[i] || !(f->cat[f->n] = strdup(cat[i]))) continue;
        f->n++;
    }
    return 0;
}

int logfilter_wants(const LogFilter *f, fmi2Status st, const char *cat)
{
    size_t i;
    if (st >= fmi2Warning) return 1;
    if (!f->on) return 0;
    if (f->n == 0) return 1;
    for (i = 0; i < f->n; i++)
        if (!strcmp(f->cat[i], "logAll") || (cat && !strcmp(f->cat[i], cat))) return 1;
    return 0;
}
