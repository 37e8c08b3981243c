/*
 * racehost.c - first instantiation of FMUs on several threads at the same moment.
 *
 * usage: racehost THREADS STEPS FMU[:SETS] [FMU[:SETS]...]
 *   FMU      unzipped FMU folder; each is loaded once (dlopen of binaries/linux64/<id>.so), so
 *            two copies of one FMU in two folders are two separately loaded copies of its binary
 *   SETS     "name=value,name=value": Real inputs set in initialization mode (others keep their
 *            start values)
 *   THREADS  threads 0..THREADS-1; thread k uses FMU number k % (number of FMUs)
 * Every thread waits on one barrier, then calls fmi2Instantiate (all at once: this is the
 * process's first instantiation, so the FMUs' loaders start Python concurrently), initialises,
 * makes STEPS fmi2DoStep calls of 0.05 s from t = 0 and reads up to 4 Real outputs (the first
 * of modelDescription.xml).
 * Output, one line per thread in thread order:
 *   "thread K fmu J ok T V1 V2 ..."   T: when fmi2Instantiate returned (s since start, %.3f);
 *                                      V: the outputs (%.17g), or
 *   "thread K fmu J FAILED <call> <status> T"
 * then "libpython N" (distinct libpython files mapped) and "done OK/THREADS".
 * Log messages go to stderr.  Exit status: 0 if every thread is ok, 1 otherwise, 2 usage.
 * With HOLD_PYINIT_NAME=<seconds>, the host first binds the loader's process-wide start-up name
 * (loader_c/pyinit_once.c) itself and releases it after that many seconds, printing
 * "released the start-up name at T": the threads must wait for it.  With NO_UNIX_SOCKETS=1 a
 * seccomp filter makes socket(AF_UNIX, ...) fail with EPERM, as some sandboxes do.
 */
#define _GNU_SOURCE           /* realpath, dl_iterate_phdr */
#include <dlfcn.h>
#include <errno.h>
#include <link.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>
#include "fmi2_min.h"
#include "pyinit_once.h"

#define MAX_FMUS 16
#define MAX_THREADS 64
#define MAX_OUT 4
#define MAX_SETS 16

typedef struct {
    void *lib;
    char guid[256], uri[4200];
    fmi2ValueReference out[MAX_OUT], in[MAX_SETS];
    double in_value[MAX_SETS];
    int n_out, n_in;
} Fmu;

typedef struct {
    Fmu *f;
    int k, j;                  /* thread index, FMU index */
    int steps;
    const char *failed;        /* the call that failed, or NULL */
    int status;
    double t_inst;             /* when fmi2Instantiate returned */
    double v[MAX_OUT];
} Job;

static pthread_barrier_t g_bar;
static struct timespec g_t0;

static double since_start(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - g_t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - g_t0.tv_nsec);
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                   fmi2String cat, fmi2String msg, ...)
{
    char text[4096];
    va_list ap;
    (void)env;
    va_start(ap, msg);                 /* msg is a printf format (FMI 2.0) */
    vsnprintf(text, sizeof text, msg, ap);
    va_end(ap);
    fprintf(stderr, "[log %s status=%d %s] %s\n", name, (int)st, cat, text);  /* one call: one line */
}

static const fmi2CallbackFunctions CB = { logger, calloc, free, NULL, NULL };

/* Value of attribute key="..." in the text s (up to the first '>'), copied into out. */
static int attr(const char *s, const char *key, char *out, size_t cap)
{
    char pat[64];
    const char *end = strchr(s, '>'), *p, *q;
    snprintf(pat, sizeof pat, " %s=\"", key);
    if (!(p = strstr(s, pat)) || (end && p > end) || !(q = strchr(p += strlen(pat), '"'))) return -1;
    if ((size_t)(q - p) >= cap) return -1;
    memcpy(out, p, (size_t)(q - p));
    out[q - p] = '\0';
    return 0;
}

/* The first MAX_OUT Real outputs of the model description xml. */
static void real_outputs(const char *xml, Fmu *f)
{
    const char *p = xml;
    char cau[32], vr[32];
    while (f->n_out < MAX_OUT && (p = strstr(p, "<ScalarVariable"))) {
        const char *close = strstr(p, "</ScalarVariable>"), *real = strstr(p, "<Real");
        if (attr(p, "causality", cau, sizeof cau) == 0 && !strcmp(cau, "output") &&
            attr(p, "valueReference", vr, sizeof vr) == 0 && real && (!close || real < close))
            f->out[f->n_out++] = (fmi2ValueReference)strtoul(vr, NULL, 10);
        p += 15;
    }
}

/* The SETS "name=value,..." of the model description xml into f->in, f->in_value. */
static int real_inputs(const char *xml, char *sets, Fmu *f)
{
    char *save = NULL, *kv, pat[300], vr[32];
    for (kv = strtok_r(sets, ",", &save); kv && f->n_in < MAX_SETS; kv = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(kv, '=');
        const char *p;
        if (!eq) return fprintf(stderr, "racehost: %s is not name=value\n", kv), -1;
        *eq = '\0';
        snprintf(pat, sizeof pat, " name=\"%s\"", kv);
        if (!(p = strstr(xml, pat)) || attr(p, "valueReference", vr, sizeof vr))
            return fprintf(stderr, "racehost: no variable %s\n", kv), -1;
        f->in[f->n_in] = (fmi2ValueReference)strtoul(vr, NULL, 10);
        f->in_value[f->n_in++] = atof(eq + 1);
    }
    return 0;
}

/* Load the FMU of the argument arg (FMU[:SETS]): modelDescription.xml, then its binary. */
static int load(char *arg, Fmu *f)
{
    static char xml[1 << 20];
    char dir[4096], path[4400], id[256], *sets = strrchr(arg, ':'), *dir_ = arg;
    FILE *fp;
    size_t n;
    if (sets && strchr(sets, '=')) *sets++ = '\0';
    else sets = NULL;
    if (!realpath(dir_, dir)) return fprintf(stderr, "racehost: no %s\n", dir_), -1;
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    if (!(fp = fopen(path, "rb"))) return fprintf(stderr, "racehost: no %s\n", path), -1;
    n = fread(xml, 1, sizeof xml - 1, fp);
    fclose(fp);
    xml[n] = '\0';
    if (attr(strstr(xml, "<CoSimulation") ? strstr(xml, "<CoSimulation") : xml, "modelIdentifier", id, sizeof id) ||
        attr(strstr(xml, "<fmiModelDescription") ? strstr(xml, "<fmiModelDescription") : xml, "guid",
             f->guid, sizeof f->guid))
        return fprintf(stderr, "racehost: cannot parse %s\n", path), -1;
    real_outputs(xml, f);
    if (sets && real_inputs(xml, sets, f) != 0) return -1;
    snprintf(f->uri, sizeof f->uri, "file://%s/resources", dir);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    if (!(f->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL))) return fprintf(stderr, "%s\n", dlerror()), -1;
    return 0;
}

#define FN(type, name) ((type)dlsym(j->f->lib, #name))
#define CHECK(call, name) do { int st_ = (int)(call); \
        if (st_ != fmi2OK) { j->failed = name; j->status = st_; return; } } while (0)

/* One thread's run after the barrier; j->failed names the first call that did not return OK
 * (the instance is then left as it is: the process ends soon after). */
static void run_job(Job *j)
{
    typedef fmi2Component (*inst_fn)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    char name[32];
    fmi2Component c;
    snprintf(name, sizeof name, "racer%d", j->k);
    pthread_barrier_wait(&g_bar);      /* every fmi2Instantiate at the same moment */
    c = FN(inst_fn, fmi2Instantiate)(name, fmi2CoSimulation, j->f->guid, j->f->uri, &CB, fmi2False, fmi2False);
    j->t_inst = since_start();
    if (!c) { j->failed = "fmi2Instantiate"; j->status = -1; return; }
    CHECK(FN(fmi2Status (*)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real),
             fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
    CHECK(FN(fmi2Status (*)(fmi2Component), fmi2EnterInitializationMode)(c), "fmi2EnterInitializationMode");
    CHECK(FN(fmi2Status (*)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *), fmi2SetReal)(
              c, j->f->in, (size_t)j->f->n_in, j->f->in_value), "fmi2SetReal");
    CHECK(FN(fmi2Status (*)(fmi2Component), fmi2ExitInitializationMode)(c), "fmi2ExitInitializationMode");
    for (int s = 0; s < j->steps; s++)
        CHECK(FN(fmi2Status (*)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean), fmi2DoStep)(
                  c, s * 0.05, 0.05, fmi2True), "fmi2DoStep");
    CHECK(FN(fmi2Status (*)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *), fmi2GetReal)(
              c, j->f->out, (size_t)j->f->n_out, j->v), "fmi2GetReal");
    for (int i = 0; i < j->f->n_out; i++)
        if (!isfinite(j->v[i])) { j->failed = "finite outputs"; j->status = i; return; }
    CHECK(FN(fmi2Status (*)(fmi2Component), fmi2Terminate)(c), "fmi2Terminate");
    FN(void (*)(fmi2Component), fmi2FreeInstance)(c);
}

static void *thread_main(void *arg)
{
    run_job(arg);
    return NULL;
}

/* Distinct libpython files mapped in this process (one is expected). */
static int count_libpython(struct dl_phdr_info *info, size_t size, void *data)
{
    (void)size;
    if (strstr(info->dlpi_name, "/libpython")) ++*(int *)data;
    return 0;
}

/* HOLD_PYINIT_NAME=<s>: hold the loaders' start-up name for s seconds on a helper thread. */
static void *holder(void *arg)
{
    int fd = *(int *)arg;
    double t;
    usleep((useconds_t)(atof(getenv("HOLD_PYINIT_NAME")) * 1e6));
    t = since_start();                 /* taken before the release: no thread can pass earlier */
    close(fd);
    printf("released the start-up name at %.3f\n", t);
    return NULL;
}

static int hold_name(pthread_t *t, int *fd)
{
    char why[256];
    if (!getenv("HOLD_PYINIT_NAME")) return 0;
    if ((*fd = shipfmu_pyinit_trylock(why, sizeof why)) < 0)
        return fprintf(stderr, "racehost: cannot hold the start-up name: %s\n", why), -1;
    printf("holding the start-up name for %s s\n", getenv("HOLD_PYINIT_NAME"));
    return pthread_create(t, NULL, holder, fd);
}

/* NO_UNIX_SOCKETS=1: from now on socket(AF_UNIX, ...) fails with EPERM (x86-64 only). */
static int forbid_unix_sockets(void)
{
    struct sock_filter f[] = {
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_socket, 0, 3),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, args[0])),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AF_UNIX, 0, 1),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | EPERM),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
    };
    struct sock_fprog prog = { sizeof f / sizeof *f, f };
    if (!getenv("NO_UNIX_SOCKETS")) return 0;
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) || prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &prog))
        return fprintf(stderr, "racehost: seccomp: %s\n", strerror(errno)), -1;
    return 0;
}

static int report(const Job *job, int nt)
{
    int ok = 0, libs = 0;
    for (int k = 0; k < nt; k++) {
        const Job *j = &job[k];
        printf("thread %d fmu %d ", j->k, j->j);
        if (j->failed) { printf("FAILED %s %d %.3f\n", j->failed, j->status, j->t_inst); continue; }
        printf("ok %.3f", j->t_inst);
        for (int i = 0; i < j->f->n_out; i++) printf(" %.17g", j->v[i]);
        printf("\n");
        ok++;
    }
    dl_iterate_phdr(count_libpython, &libs);
    printf("libpython %d\ndone %d/%d\n", libs, ok, nt);
    return ok == nt ? 0 : 1;
}

int main(int argc, char **argv)
{
    static Fmu fmu[MAX_FMUS];
    static Job job[MAX_THREADS];
    pthread_t t[MAX_THREADS], ht;
    int nt = argc > 1 ? atoi(argv[1]) : 0, steps = argc > 2 ? atoi(argv[2]) : 0, nf = argc - 3, hfd = -1;
    clock_gettime(CLOCK_MONOTONIC, &g_t0);
    if (argc < 4 || nt < 1 || nt > MAX_THREADS || steps < 0 || nf > MAX_FMUS)
        return fprintf(stderr, "usage: racehost THREADS STEPS FMU[:SETS] [FMU[:SETS]...]\n"), 2;
    for (int i = 0; i < nf; i++)
        if (load(argv[3 + i], &fmu[i]) != 0) return 1;
    if (hold_name(&ht, &hfd) != 0 || forbid_unix_sockets() != 0) return 1;
    pthread_barrier_init(&g_bar, NULL, (unsigned)nt);
    for (int k = 0; k < nt; k++) {
        job[k] = (Job){ .f = &fmu[k % nf], .k = k, .j = k % nf, .steps = steps };
        pthread_create(&t[k], NULL, thread_main, &job[k]);
    }
    for (int k = 0; k < nt; k++) pthread_join(t[k], NULL);
    if (hfd >= 0) pthread_join(ht, NULL);
    return report(job, nt);
}
