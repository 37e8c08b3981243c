/*
 * shim_step.c - the container's time grid: fmi2SetupExperiment and fmi2DoStep.
 *
 * fmu-manipulation-toolbox 2.0's runtime steps its inner FMUs by the inner step of
 * resources/container.txt (read once, at fmi2Instantiate) and keeps its time on the grid
 * t0 + k * step.  Measured on its fmi2DoStep(t, h): it takes floor((t + h - now + 1e-8) / step)
 * inner steps from its own time `now` (t itself is not looked at) and returns fmi2OK whatever
 * that leaves.  So a host step of 0.01 s with a 0.05 s inner step returned the start values at
 * t = 0.01 ... 0.04 and the 0.05 s values at 0.05 ... 0.09; 0.07 s steps reported at t = 0.07
 * the state of 0.05, at 0.14 that of 0.10; a step 1.1e-8 s short of a multiple took one inner
 * step fewer.  It also takes the host's tolerance (fmi2SetupExperiment) as its time tolerance:
 * with tolerance 0.1 it never stepped at all, still answering fmi2OK.
 *
 * The runtime cannot take another inner step (nothing but container.txt sets it) and a step
 * that does not end on the grid cannot be computed by inner FMUs stepping `step` at a time, so
 * this file checks each step first and refuses, with fmi2Error and the reason logged, a step
 * that does not start at the container's time or does not end on its grid (within TIME_TOL).
 * Every other step (any whole multiple, constant or not) goes to the runtime unchanged, which
 * then computes exactly what it computed before.  The host's tolerance is not passed on: the
 * runtime keeps its own 1e-8 s (the inner FMUs get no tolerance; the project's ignore it).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "shim.h"

#define EXPORT __attribute__((visibility("default")))
#define TIME_TOL 5e-9            /* [s]: half the runtime's 1e-8 s, so that it takes exactly the
                                    number of inner steps the check counted */

/* The line after "# Internal time step in seconds" of container.txt, as the runtime reads it. */
int read_inner_step(const char *resources, double *step, char *why, size_t cap)
{
    char path[4200], line[512];
    int next = 0;
    FILE *f;
    *step = 0.0;
    if (snprintf(path, sizeof path, "%s/" CONTAINER_TXT, resources) >= (int)sizeof path)
        return snprintf(why, cap, "resource path too long"), -1;
    if (!(f = fopen(path, "r"))) return snprintf(why, cap, "cannot open %s", path), -1;
    while (fgets(line, sizeof line, f)) {
        if (next) {
            if (sscanf(line, "%le", step) != 1) *step = 0.0;
            break;
        }
        next = !strncmp(line, "# Internal time step", 20);
    }
    fclose(f);
    if (!(*step > 0.0) || !isfinite(*step))
        return snprintf(why, cap, "%s has no positive internal time step", path), -1;
    return 0;
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol,
                                      fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1)
{
    Shim *s = shim_of(c);
    fmi2Status (*fn)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real), st;
    *(void **)&fn = runtime_fn(s, R_SetupExperiment);
    if (!fn) return fmi2Error;
    if (tolDef)
        shim_log(s, fmi2OK, "container: tolerance %g not passed on (the runtime would compare "
                 "times with it)", tol);
    st = fn(s->inner, fmi2False, 0.0, t0, stopDef, t1);
    if (st <= fmi2Warning) s->t0 = t0, s->k = 0, s->broken = 0;
    return st;
}

/* 0 and *n = inner steps if the step (t, h) is on the grid; else 1, the reason logged. */
static int refused(Shim *s, double t, double h, long long *n)
{
    double now = s->t0 + s->step * (double)s->k, m = (t + h - now) / s->step;
    if (s->broken)
        return shim_log(s, fmi2Error, "container: fmi2DoStep refused: an earlier step failed; "
                        "only fmi2Reset or fmi2FreeInstance may follow"), 1;
    if (!(fabs(t - now) <= TIME_TOL))
        return shim_log(s, fmi2Error, "container: fmi2DoStep from t = %.15g s, but the container "
                        "is at t = %.15g s (a step starts where the previous one ended)", t, now), 1;
    *n = isfinite(m) ? llround(m) : 0;
    if (*n < 1 || !(fabs(t + h - (s->t0 + s->step * (double)(s->k + *n))) <= TIME_TOL))
        return shim_log(s, fmi2Error, "container: communication step %.15g s is not a multiple of "
                        "the inner step %.15g s (use n x %.15g s, n = 1, 2, ...)", h, s->step, s->step), 1;
    return 0;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior)
{
    Shim *s = shim_of(c);
    fmi2Status (*fn)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean), st;
    long long n = 0;
    *(void **)&fn = runtime_fn(s, R_DoStep);
    if (!fn || refused(s, t, h, &n)) return fmi2Error;
    st = fn(s->inner, t, h, noPrior);
    if (st <= fmi2Warning) s->k += n;
    else s->broken = 1;          /* where the runtime stopped is unknown */
    return st;
}
