/* client.h - what the client library's files share: client.c (process, channel, faults),
 * client_shm.c (fast path), spawn.c (process start), client_args.c (argument checks),
 * client_fmi.c and client_state.c (the exported functions).
 * Built with -fvisibility=hidden: only the fmi2 and shipfmu_ functions are exported. */
#ifndef SHIPFMU_CLIENT_H
#define SHIPFMU_CLIENT_H
#include <pthread.h>
#include <stddef.h>
#include <sys/types.h>
#include "fmi2_min.h"
#include "ipc.h"
#include "shm.h"

#define EXPORT __attribute__((visibility("default")))
#define INST_MAGIC 0x53484950u      /* "SHIP": a live client instance */
#define LDSO "/lib64/ld-linux-x86-64.so.2"   /* the x86-64 ABI's program interpreter */
#define PATH_CAP 4096

typedef struct State State;         /* an FMU state handed to the host (client_state.c) */
typedef struct Inst Inst;
struct Inst {
    unsigned magic;
    pthread_mutex_t lock;           /* one call at a time on this instance */
    Chan ch;                        /* socket to the instance's server process */
    int out_fd;                     /* read end of the server's stdout+stderr (non-blocking) */
    pid_t pid;                      /* the server process (0 once reaped) */
    int dead;                       /* the server is gone: every call fails ... */
    char why[1024];                 /* ... and why */
    int pending;                    /* op of a posted request whose reply is not taken (async) */
    fmi2CallbackFunctions cb;       /* the host's callbacks */
    char name[256];                 /* instance name, for the host's logger */
    Buf tx;                         /* request being built */
    Rd rep;                         /* reply of the current call, after its status */
    Shm *shm;                       /* fast path (shm.h), NULL: socket only */
    uint32_t rep0;                  /* shm: reply sequence number when the request was posted */
    uint32_t logs_seen;             /* K_LOG messages delivered so far (shm path) */
    char *rx;                       /* private copy of the last reply taken from shm */
    size_t rx_cap;
    double last_drain;              /* when server output was last read (shm path), s */
    char line[2048];                /* partial line of server output */
    size_t line_len;
    pid_t owner;                    /* the process that instantiated (a forked child may not use it) */
    int timeout_ms;                 /* watchdog: longest wait for a reply (< 0: none) */
    State *states;                  /* the live FMU states handed out (pointers compared only) */
    Inst *next_live;                /* registry of live instances (client_live.c) */
    uint32_t spin_ns[OP_COUNT];     /* adaptive spin before sleeping, per op (shm.h) */
};

/* One process start (spawn.c): argv = { LDSO, server, inproc, channel, NULL }. */
typedef struct {
    char *argv[5], **envp;                 /* see child() in spawn.c; envp from model_env() */
    int sock, outw, devnull, shm;          /* shm: memfd or -1 */
    pid_t parent, pid;
    int err;
} Spawn;

int spawn(Spawn *s);                /* 0, or -1 with s->err */
char **model_env(void);             /* PATH + the host's numerics/threading variables (spawn.c) */
void free_env(char **env);

/* Log through the host's logger as data ("%s"), whatever the text contains. */
void ilog(const Inst *in, fmi2Status st, const char *fmt, ...);

/* fmi2Instantiate's arguments (client_args.c; bindir: this library's folder): 0, or -1 with the
 * reason logged (when there is a logger).  `res` receives the decoded resource folder. */
int check_instantiate(Inst *in, const char *bindir, fmi2String name, fmi2Type type,
                      fmi2String guid, fmi2String uri,
                      const fmi2CallbackFunctions *cb, char *res, size_t cap);

/* Start the server for `in` (binaries dir, model identifier); 0 or -1 with in->why set. */
int start_server(Inst *in, const char *bindir, const char *id);

/* One request (in->tx) and its reply: post() sends it, await_reply() waits for the reply while
 * delivering logs and output, and returns its status, or fmi2Error after the server died
 * (in->dead, reason logged).  roundtrip() = both.  timeout_ms < 0: no timeout. */
int post(Inst *in, int op);
fmi2Status await_reply(Inst *in, int op, int timeout_ms);
fmi2Status roundtrip(Inst *in, int op, int timeout_ms);

/* Stop the server: ask it (unless dead), wait for its exit and output, reap; close channels. */
void stop_server(Inst *in);

const char *op_name(int op);

/* The registry of live instances (client_live.c): a host's pointer is compared with those handed
 * out, never dereferenced before it matches one; instances of a forked parent are refused. */
void live_add(Inst *in);
void live_remove(Inst *in);
Inst *live_find(fmi2Component c);     /* the instance, or NULL: not one of ours (now) */
int owned_here(Inst *in, int op);     /* 1, or 0 with the refusal logged (forked child) */
pid_t this_process(void);            /* getpid(), kept (and renewed after fork) */
void spawn_after_fork(void);          /* spawn.c: the spawner thread is gone in a child */
int env_timeout_ms(void);             /* SHIPFMU_TIMEOUT_S, default DEFAULT_TIMEOUT_S */
void free_states(Inst *in);           /* client_state.c: the host handles of a freed instance */
#define DEFAULT_TIMEOUT_S 600

/* Shared by the client's files. */
Inst *call_begin(fmi2Component c, int op); /* lock a live instance, start request op; or NULL */
fmi2Status call_end(Inst *in, fmi2Status st);   /* unlock, return st */
void deliver_log(Inst *in, char *payload, uint32_t len);
int drain_output(Inst *in, int wait_ms, fmi2Status st);
void died(Inst *in, int op);
void kill_server(Inst *in);
int post_shm(Inst *in, int op);
fmi2Status await_shm(Inst *in, int op, int timeout_ms);
#endif
