/*
 * spawn.c - start a server process: fork+exec from ONE long-lived helper thread of this library
 * (the "spawner"), because PR_SET_PDEATHSIG fires when the *thread* that forked exits, and hosts
 * instantiate from worker threads that may end before the instance does.  Between fork and exec
 * the child makes async-signal-safe calls only (see child()).
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>
#include "client.h"

extern char **environ;

/* The host variables that change a model's numerics or threading and so must reach the model
 * process (docs/fmi-tools.md section 1): BLAS/LAPACK kernels and threads (OpenBLAS also reads
 * GOTO_*, from its GotoBLAS origin; BLIS, MKL), OpenMP runtimes (GNU, LLVM/Intel), numpy's CPU
 * dispatch (NPY_DISABLE_CPU_FEATURES ...) and numexpr.  Nothing else of the host's environment
 * crosses: no LD_*, no PYTHON*, no HOME. */
static const char *const KEEP[] = { "OPENBLAS_", "GOTO", "BLIS_", "MKL_", "OMP_",
                                    "GOMP_", "KMP_", "NPY_", "NUMEXPR_", NULL };

static int kept(const char *var)
{
    for (int i = 0; KEEP[i]; i++)
        if (strncmp(var, KEEP[i], strlen(KEEP[i])) == 0 && strchr(var, '=')) return 1;
    return 0;
}

/* The model process's environment: PATH, then copies of the kept variables of the host (taken
 * now, in the instantiating thread: the child only reads this array).  NULL if out of memory. */
char **model_env(void)
{
    size_t n = 0, k = 0;
    char **env;
    for (char **e = environ; e && *e; e++) n += kept(*e);
    if (!(env = calloc(n + 2, sizeof *env))) return NULL;
    if (!(env[k++] = strdup("PATH=/usr/bin:/bin"))) { free(env); return NULL; }
    for (char **e = environ; e && *e && k < n + 1; e++)
        if (kept(*e) && !(env[k++] = strdup(*e))) { free_env(env); return NULL; }
    return env;
}

void free_env(char **env)
{
    for (char **e = env; e && *e; e++) free(*e);
    free(env);
}

/* In the forked child: async-signal-safe calls only, then exec.  Never returns. */
static void child(const Spawn *s)
{
    struct sigaction dfl;
    sigset_t none;
    int sig, fd_s, fd_o, fd_n, fd_m, first;
    prctl(PR_SET_PDEATHSIG, SIGKILL);           /* dies with the spawner thread = the host */
    if (getppid() != s->parent) _exit(127);     /* the host died before prctl */
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    for (sig = 1; sig < NSIG; sig++) sigaction(sig, &dfl, NULL);   /* drop inherited SIG_IGN */
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    setpgid(0, 0);
    fd_s = fcntl(s->sock, F_DUPFD, 10);         /* out of the way of 0..3, without CLOEXEC */
    fd_o = fcntl(s->outw, F_DUPFD, 10);
    fd_n = fcntl(s->devnull, F_DUPFD, 10);
    fd_m = s->shm >= 0 ? fcntl(s->shm, F_DUPFD, 10) : -1;
    if (fd_s < 0 || fd_o < 0 || fd_n < 0 || dup2(fd_n, 0) < 0 || dup2(fd_o, 1) < 0 ||
        dup2(fd_o, 2) < 0 || dup2(fd_s, SERVER_FD) < 0 || (fd_m >= 0 && dup2(fd_m, SHM_FD) < 0))
        _exit(126);
    first = fd_m >= 0 ? SHM_FD + 1 : SERVER_FD + 1;
    if (syscall(SYS_close_range, first, ~0U, 0) != 0)
        for (int fd = first; fd < 4096; fd++) close(fd);
    if (access(s->argv[1], X_OK) == 0)          /* argv = { LDSO, server, inproc, chan, NULL } */
        execve(s->argv[1], s->argv + 1, s->envp);
    execve(LDSO, s->argv, s->envp);             /* no exec bit: let ld.so map it */
    _exit(127);
}

/* Run one Spawn: fork (no atfork handlers of the host) and exec. */
static void do_spawn(Spawn *s)
{
#if defined(__GLIBC__) && __GLIBC_PREREQ(2, 34)
    pid_t pid = _Fork();
#else
    pid_t pid = fork();
#endif
    if (pid == 0) child(s);
    s->err = pid < 0 ? errno : 0;
    s->pid = pid;
}

static pthread_mutex_t g_sp_one = PTHREAD_MUTEX_INITIALIZER;   /* one request at a time */
static pthread_mutex_t g_sp_mu = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t g_sp_cv = PTHREAD_COND_INITIALIZER;
static Spawn *g_sp_req;                         /* pending request, NULL when idle */
static int g_sp_done, g_sp_started;

static void *spawner(void *arg)
{
    (void)arg;
    pthread_mutex_lock(&g_sp_mu);
    for (;;) {
        while (!g_sp_req || g_sp_done) pthread_cond_wait(&g_sp_cv, &g_sp_mu);
        do_spawn(g_sp_req);
        g_sp_done = 1;
        pthread_cond_broadcast(&g_sp_cv);
    }
    return NULL;
}

/* Hand `s` to the spawner thread (started on first use, all signals blocked). */
int spawn(Spawn *s)
{
    int rc = 0;
    pthread_mutex_lock(&g_sp_one);
    pthread_mutex_lock(&g_sp_mu);
    if (!g_sp_started) {
        pthread_t t;
        sigset_t all, old;
        sigfillset(&all);
        pthread_sigmask(SIG_SETMASK, &all, &old);
        rc = pthread_create(&t, NULL, spawner, NULL);
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        if (rc == 0) { pthread_detach(t); g_sp_started = 1; }
    }
    if (rc == 0) {
        g_sp_req = s;
        g_sp_done = 0;
        pthread_cond_broadcast(&g_sp_cv);
        while (!g_sp_done) pthread_cond_wait(&g_sp_cv, &g_sp_mu);
        g_sp_req = NULL;
        g_sp_done = 0;
    }
    pthread_mutex_unlock(&g_sp_mu);
    pthread_mutex_unlock(&g_sp_one);
    if (rc) s->err = rc;
    return s->pid > 0 ? 0 : -1;
}


/* In a forked child (client_live.c's fork handler): the spawner thread and whatever thread held
 * these locks exist in the parent only.  Start with no spawner; the next spawn() makes one. */
void spawn_after_fork(void)
{
    pthread_mutex_init(&g_sp_one, NULL);
    pthread_mutex_init(&g_sp_mu, NULL);
    pthread_cond_init(&g_sp_cv, NULL);
    g_sp_req = NULL;
    g_sp_done = g_sp_started = 0;
}
