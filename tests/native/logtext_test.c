/*
 * logtext_test.c - table test of orchestrator/fmubuild/loader_c/logtext.c: shipfmu_escape
 * (doubling, the needed length, cutting when the buffer is short) and the LogFilter rules.
 * Prints "FAIL ..." per mismatch and "ok N" at the end; exit status 0 iff every case holds.
 */
#include <stdio.h>
#include <string.h>
#include "logtext.h"

static int n_ok, n_fail;

static void check(int cond, const char *what)
{
    if (cond) n_ok++;
    else n_fail++, printf("FAIL %s\n", what);
}

typedef struct { const char *in; char c; size_t cap; const char *out; size_t need; } Esc;

static const Esc ESC[] = {
    { "FMU#0: loading", '#', 64, "FMU##0: loading", 15 },
    { "##", '#', 64, "####", 4 },
    { "#r12#", '#', 64, "##r12##", 7 },             /* references become literal text too */
    { "100%", '%', 64, "100%%", 5 },
    { "no mark", '#', 64, "no mark", 7 },
    { "", '#', 64, "", 0 },
    { NULL, '#', 64, "", 0 },
    { "a#b", '#', 3, "a", 4 },                      /* "a##" does not fit in 3: cut before '#' */
    { "a#b", '#', 4, "a##", 4 },
    { "a#b", '#', 1, "", 4 },
};

static void escape_cases(void)
{
    char out[64], what[128];
    for (size_t i = 0; i < sizeof ESC / sizeof ESC[0]; i++) {
        size_t need = shipfmu_escape(ESC[i].in, ESC[i].c, out, ESC[i].cap);
        snprintf(what, sizeof what, "escape(\"%s\", cap %zu) = \"%s\" (%zu)", ESC[i].in ? ESC[i].in : "NULL",
                 ESC[i].cap, out, need);
        check(!strcmp(out, ESC[i].out) && need == ESC[i].need, what);
    }
    check(shipfmu_escape("x#y", '#', NULL, 0) == 4, "escape without a buffer counts the length");
}

static void filter_cases(void)
{
    LogFilter f = { 0, 0, NULL };
    const fmi2String info[] = { "Info" }, all[] = { "logAll" };
    check(logfilter_wants(&f, fmi2Warning, "Warning") && logfilter_wants(&f, fmi2Error, NULL),
          "warnings and errors pass with logging off");
    check(!logfilter_wants(&f, fmi2OK, "Info"), "fmi2OK is dropped with logging off");
    check(logfilter_set(&f, fmi2True, 0, NULL) == 0 && logfilter_wants(&f, fmi2OK, "Info"),
          "logging on, no categories: every message");
    check(logfilter_set(&f, fmi2True, 1, info) == 0 && logfilter_wants(&f, fmi2OK, "Info")
          && !logfilter_wants(&f, fmi2OK, "Other") && !logfilter_wants(&f, fmi2OK, NULL),
          "one category: only it");
    check(logfilter_set(&f, fmi2True, 1, all) == 0 && logfilter_wants(&f, fmi2OK, "Other"), "logAll");
    check(logfilter_set(&f, fmi2True, 2, NULL) == -1, "categories without an array are refused");
    check(logfilter_set(&f, fmi2False, 1, info) == 0 && !logfilter_wants(&f, fmi2OK, "Info"),
          "logging off again");
    logfilter_free(&f);
    check(f.n == 0 && f.cat == NULL, "free empties the filter");
}

int main(void)
{
    escape_cases();
    filter_cases();
    printf("ok %d\n", n_ok);
    return n_fail != 0;
}
