/*
 * pyinit_once.c - a process-wide lock around starting Python, held across separately loaded
 * copies of the loader.
 *
 * Why: every FMU carries its own copy of the loader (binaries/linux64/<id>.so, a different file
 * per FMU), so a host that loads several FMUs has several copies, each with its own statics:
 * the pthread mutex of loader.c guards one copy only.  Two copies whose first fmi2Instantiate
 * ran at the same moment on two threads both started the process's libpython: 10 of 10 runs
 * crashed (SIGSEGV in Py_InitializeEx, or an abort) or hung.  The lock must therefore live
 * outside the loader's memory, and it must need no writable folder and leave nothing behind.
 *
 * How: the lock is the name "\0shipfmu-pyinit-<pid namespace inode>-<pid>" in Linux's abstract
 * AF_UNIX namespace.  bind() of a name is atomic: exactly one socket holds it, whichever copy of
 * the loader (or thread) asked, so a successful bind is "lock taken" and close() is "lock
 * released".  The kernel drops the name when its last descriptor is closed, so nothing is left
 * behind, not even after a crash.  The name carries the pid, so a forked child has a name of its
 * own, and the pid namespace, since processes of two pid namespaces can share one network
 * namespace (which scopes abstract names) and one pid.  The descriptor is close-on-exec.
 *
 * What the loader does under the lock (loader.c, start_python): look for a Python C API in the
 * process, and start it if nobody has (Py_InitializeEx, or the bundled Python of a standalone
 * FMU), then release the GIL (PyEval_SaveThread), and only then release the lock.  Every other
 * thread waits for the lock (polling bind every 2 ms, at most shipfmu_pyinit_timeout() seconds,
 * then fmi2Instantiate fails with the reason), finds Python initialised, and goes on: pythonfmu
 * takes the GIL with PyGILState_Ensure.  A failed start releases the lock like a successful
 * one: the next thread tries on its own (its FMU may carry a working bundle).
 *
 * Why the waiters wait for the lock and not for Py_IsInitialized() (CPython 3.11,
 * Python/pylifecycle.c, init_interp_main): _PyRuntime.initialized, which Py_IsInitialized()
 * returns, is set to 1 *before* `import site` runs, and Py_InitializeEx returns only after it;
 * all that time the starting thread holds the GIL (measured on 3.11.7: a sitecustomize module
 * sees Py_IsInitialized() == 1).  A thread that went on at Py_IsInitialized() could run the
 * FMU's Python code while site is still filling sys.path (the GIL is handed over every switch
 * interval); and a loader calling Py_InitializeEx then returns at once (bpo-33932: "calling
 * Py_Initialize() twice does nothing") without a thread state, so its PyEval_SaveThread is a
 * fatal error (one of the measured aborts).  The lock covers the whole start instead.
 *
 * Limits: a host that forks while another thread holds the lock leaves the parent's name held
 * by the child's copy of the descriptor until the child execs or exits; a later first
 * instantiation of another FMU in the parent then waits for that or for the timeout.  Where
 * AF_UNIX sockets are forbidden (a seccomp filter), the loader falls back to its own mutex and
 * logs a warning.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>
#include "pyinit_once.h"

#define POLL_NS 2000000L          /* 2 ms between two tries of a waiting thread */

/* The lock's abstract name in addr; its length for bind(). */
static socklen_t lock_name(struct sockaddr_un *addr)
{
    char ns[64];
    unsigned long long ino = 0;   /* 0 if /proc is not mounted: the pid alone */
    ssize_t n = readlink("/proc/self/ns/pid", ns, sizeof ns - 1);
    int len;
    if (n > 0) {
        ns[n] = '\0';
        if (sscanf(ns, "pid:[%llu]", &ino) != 1) ino = 0;
    }
    memset(addr, 0, sizeof *addr);
    addr->sun_family = AF_UNIX;   /* sun_path[0] = '\0': the abstract namespace */
    len = snprintf(addr->sun_path + 1, sizeof addr->sun_path - 1, "shipfmu-pyinit-%llu-%ld",
                   ino, (long)getpid());
    return (socklen_t)(offsetof(struct sockaddr_un, sun_path) + 1 + (size_t)len);
}

int shipfmu_pyinit_trylock(char *why, size_t cap)
{
    struct sockaddr_un addr;
    socklen_t len = lock_name(&addr);
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0), err;
    if (fd < 0) {
        snprintf(why, cap, "socket(AF_UNIX) failed: %s", strerror(errno));
        return PYINIT_UNAVAILABLE;
    }
    if (bind(fd, (struct sockaddr *)&addr, len) == 0) return fd;   /* never listens */
    err = errno;
    close(fd);
    if (err == EADDRINUSE) return PYINIT_BUSY;
    snprintf(why, cap, "bind(@%s) failed: %s", addr.sun_path + 1, strerror(err));
    return PYINIT_UNAVAILABLE;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int shipfmu_pyinit_lock(double timeout, char *why, size_t cap)
{
    const struct timespec pause = { 0, POLL_NS };
    double deadline = now_s() + timeout;
    for (;;) {
        int fd = shipfmu_pyinit_trylock(why, cap);
        if (fd != PYINIT_BUSY) return fd;
        if (now_s() >= deadline) {
            snprintf(why, cap, "another thread of this process has been starting Python for "
                     "%g s (SHIPFMU_PYINIT_TIMEOUT sets this wait)", timeout);
            return PYINIT_TIMEOUT;
        }
        nanosleep(&pause, NULL);
    }
}

void shipfmu_pyinit_unlock(int fd)
{
    if (fd >= 0) close(fd);       /* the kernel drops the name with its last descriptor */
}

double shipfmu_pyinit_timeout(void)
{
    const char *s = getenv("SHIPFMU_PYINIT_TIMEOUT");
    char *end;
    double t = s ? strtod(s, &end) : 0.0;
    return (s && end != s && t > 0.0) ? t : PYINIT_DEFAULT_TIMEOUT;
}
