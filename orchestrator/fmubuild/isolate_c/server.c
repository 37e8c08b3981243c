/*
 * server.c - shipfmu_server: runs ONE instance of an FMU in its own process.
 *
 * Started by the client library (client.c) from fmi2Instantiate with
 *     argv = { "shipfmu_server", "<binaries/linux64>/<id>_inproc.so", "shm" | "socket", NULL }
 *     fd 3 = the instance's socket (ipc.h), fd 1 and 2 = a pipe read by the client,
 *     fd 0 = /dev/null, an almost empty environment, PR_SET_PDEATHSIG(SIGKILL) already set.
 * It dlopen's the in-process binary of the FMU (the project's loader, loader.c), which finds no
 * Python in this process and so starts the CPython bundled in the FMU's resources/python/; then
 * it answers requests until fmi2FreeInstance (reply, then exit) or EOF on the socket (exit).
 * Logger calls of the model become K_LOG messages sent before the request's reply.
 * A watchdog thread exits the process as soon as the client's end of the socket closes, even
 * while the model is busy in a long call (the host died or freed us).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "fmi2_min.h"
#include <sys/mman.h>
#include "ipc.h"
#include "server.h"
#include "shm.h"

static pthread_mutex_t g_send = PTHREAD_MUTEX_INITIALIZER;   /* one writer at a time */
fmi2Component g_comp;
const char *g_inproc;
static Shm *g_shm;                   /* fast path (shm.h), NULL: socket only */

/* Send a finished message; exit if the client is gone (nobody to serve). */
static void send_msg(Buf *b)
{
    int rc;
    if (buf_finish(b) != 0) return;
    pthread_mutex_lock(&g_send);
    rc = send_all(SERVER_FD, b->p, b->len);
    pthread_mutex_unlock(&g_send);
    if (rc != 0) _exit(0);
}

/* Send a log message (text is data, never a format on the client side). */
void send_log(int status, const char *category, const char *text)
{
    Buf b = { 0 };
    buf_start(&b, K_LOG, 0);
    put_i32(&b, status);
    put_str(&b, category ? category : "logAll");
    put_str(&b, text);
    send_msg(&b);
    free(b.p);
    if (g_shm) __atomic_add_fetch(&g_shm->logs, 1, __ATOMIC_SEQ_CST);   /* after it is sent */
}

/* The FMI logger given to the model.  FMI makes `msg` a printf format; the loader (loader_c) in
 * front of the model passes every message as a format without conversions, each '%' of the text
 * doubled, so a printf-style host prints it exactly.  Here it is undone by hand ("%%" -> "%"),
 * never by a printf, which would read garbage arguments for any other '%' that slipped through.
 * A ("%s", text) pair also takes its one argument.  The text reaches the client as data. */
void srv_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                fmi2String cat, fmi2String msg, ...)
{
    const char *text = msg ? msg : "";
    char *plain;
    size_t i, j;
    va_list ap;
    (void)env; (void)name;
    va_start(ap, msg);
    if (msg && strcmp(msg, "%s") == 0) text = va_arg(ap, const char *);
    va_end(ap);
    if (!text) text = "(null)";
    if (text != msg || !(plain = malloc(strlen(text) + 1))) {
        send_log(st, cat, text);
        return;
    }
    for (i = j = 0; text[i]; i++, j++) {
        plain[j] = text[i];
        if (text[i] == '%' && text[i + 1] == '%') i++;
    }
    plain[j] = '\0';
    send_log(st, cat, plain);
    free(plain);
}

static void *watchdog(void *arg)
{
    struct pollfd p = { SERVER_FD, POLLRDHUP, 0 };
    (void)arg;
    for (;;) {
        int k = poll(&p, 1, -1);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0 || (p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL))) _exit(0);
    }
    return NULL;
}

/* Next request: from the shared area (waiting on its futex) or the socket. 0 = leave. */
static int next_request(Chan *ch, int *kind, int *op, char **payload, uint32_t *len)
{
    static uint32_t last;
    static uint32_t spin_ns[OP_COUNT];           /* keyed by the request answered last */
    static int prev;
    if (g_shm) {
        uint32_t n;
        if (!shm_spin(&g_shm->req, last, &spin_ns[prev], &g_shm->cli_posted))       /* then sleep; host death: */
            shm_wait(&g_shm->req, last, &g_shm->srv_wait, -1);  /* watchdog, pdeathsig */
        last = LOAD(&g_shm->req);
        if ((n = LOAD(&g_shm->len)) != 0) {
            uint32_t hl;
            if (n < IPC_HDR || n > SHM_DATA) return 0;
            memcpy(&hl, g_shm->data, sizeof hl);
            if (hl != n - IPC_HDR) return 0;
            *kind = (unsigned char)g_shm->data[4];
            *op = (unsigned char)g_shm->data[5];
            prev = *op < OP_COUNT ? *op : 0;
            *payload = g_shm->data + IPC_HDR;
            *len = hl;
            return 1;
        }                                        /* n == 0: this one came on the socket */
    }
    return chan_next(ch, kind, op, payload, len) == 1;
}

/* Send the reply: into the shared area when it fits, else on the socket (posted first). */
static void reply(Buf *b)
{
    if (!g_shm) { send_msg(b); return; }
    if (buf_finish(b) != 0) return;
    if (b->len <= SHM_DATA) {
        memcpy(g_shm->data, b->p, b->len);
        STORE(&g_shm->len, (uint32_t)b->len);
        shm_post(&g_shm->rep, &g_shm->cli_wait, &g_shm->srv_posted);
        return;
    }
    STORE(&g_shm->len, 0);                     /* too big: posted first, so that the client */
    shm_post(&g_shm->rep, &g_shm->cli_wait, &g_shm->srv_posted);   /* reads the socket while it is sent */
    send_msg(b);
}

/* Map the shared area (argv[2] "shm") and start the watchdog; 0, or the exit status. */
static int setup(int argc, char **argv)
{
    pthread_t wd;
    if (argc != 3) {
        fprintf(stderr, "usage: shipfmu_server INPROC_SO shm|socket (started by the FMU: "
                "fd 3 = socket, fd 4 = shared area)\n");
        return 2;
    }
    g_inproc = argv[1];
    if (!strcmp(argv[2], "shm")) {
        void *m = mmap(NULL, SHM_SIZE, PROT_READ | PROT_WRITE, MAP_SHARED, SHM_FD, 0);
        if (m == MAP_FAILED) return 1;
        g_shm = m;
        close(SHM_FD);                             /* the mapping stays */
    }
    signal(SIGPIPE, SIG_IGN);                  /* a gone client shows up as EPIPE */
    setvbuf(stdout, NULL, _IOLBF, 0);
    return pthread_create(&wd, NULL, watchdog, NULL) != 0;
}

int main(int argc, char **argv)
{
    Chan ch = { SERVER_FD, NULL, 0, 0, 0 };
    Buf out = { 0 };
    int rc = setup(argc, argv);
    if (rc) return rc;
    for (;;) {
        int kind, op;
        char *payload;
        uint32_t len;
        Rd r;
        if (!next_request(&ch, &kind, &op, &payload, &len) || kind != K_REQ)
            _exit(0);                          /* EOF: the client closed or died */
        r = (Rd){ payload, len, 0, 0 };
        buf_start(&out, K_REP, op);
        if (op == OP_FREE) {                   /* free, answer, leave through exit() so the */
            if (g_comp) F.FreeInstance(g_comp);    /* loader's exit handlers run (flush stdio) */
            g_comp = NULL;
            put_i32(&out, fmi2OK);
            reply(&out);
            fflush(NULL);
            exit(0);
        }
        serve(op, &r, &out);
        reply(&out);
    }
}
