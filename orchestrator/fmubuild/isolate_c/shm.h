/* shm.h - the fast path of the channel: one shared page area per instance (a memfd, fd 4 in the
 * server) carrying the request and the reply, with futex wake-ups instead of socket reads.
 *
 * The socket (ipc.h) stays: it carries K_LOG messages, any message larger than SHM_DATA, and it
 * is how each side notices that the other died (EOF / POLLHUP).  Per call:
 *   client: message -> data (len = its size; len 0 = "it is on the socket"), req++, wake;
 *   server: waits for req to change, answers into data the same way, rep++, wake;
 *   client: waits for rep to change (futex with a timeout: it checks the socket for the
 *           server's death and drains output meanwhile), reads the `logs` count of K_LOG
 *           messages sent before the reply and delivers them, copies the reply out.
 * Lost wake-ups are excluded by the usual flag protocol: the waiter announces itself (`*_wait`)
 * and re-checks the sequence number, the waker bumps the number and wakes only if announced;
 * FUTEX_WAIT itself re-checks the number atomically.  Everything is seq_cst.
 *
 * Spin before sleeping: waking a sleeping process on an idle core costs tens of microseconds
 * (the core leaves its idle state), far more than a GetReal's whole round trip.  So each side
 * first polls the number for a while (shm_spin), then sleeps on the futex as before.  The poll
 * yields the core every 16 checks: a woken process is often queued on its waker's core (the
 * scheduler's wake-affine placement), and a spin that kept that core would delay the very answer
 * it waits for by its whole length (measured: a 50 us spin without yields made the round trip
 * 105 us, the spin never catching).  The spin is bounded (SPIN_MAX_NS) and adaptive: its budget
 * covers the waits it caught for the same kind of call (4 times the longest recent one; the
 * client keys it by the request, the server by the request it answered last) and halves at each
 * wait it did not catch, so a wait that is always long (a DoStep of milliseconds, the master busy
 * with other FMUs) soon spins only SPIN_MIN_NS, and a short wait is caught without a sleep.  On
 * a machine whose cores are busy, spinning stops for a while (see shm_spin).
 */
#ifndef SHIPFMU_SHM_H
#define SHIPFMU_SHM_H
#include <errno.h>
#include <sched.h>
#include <linux/futex.h>
#include <stdint.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

typedef struct {
    uint32_t req, rep;               /* sequence numbers: request posted, reply posted */
    uint32_t srv_wait, cli_wait;     /* the server / client is (about to be) asleep */
    uint32_t logs;                   /* K_LOG messages the server has sent on the socket */
    uint32_t len;                    /* bytes of the message in data; 0 = on the socket */
    uint32_t pad0;
    uint64_t srv_posted, cli_posted; /* when each side last posted, CLOCK_MONOTONIC ns (shm_spin) */
    uint32_t pad[6];                 /* data starts on its own cache line */
    char data[];
} Shm;

#ifndef SHM_SIZE
#define SHM_SIZE (1u << 20)            /* client and server must agree: built together */
#endif
#define SHM_DATA (SHM_SIZE - sizeof(Shm))
#define SHM_FD 4                     /* the memfd's number in the server process */

#define LOAD(p) __atomic_load_n((p), __ATOMIC_SEQ_CST)
#define STORE(p, v) __atomic_store_n((p), (v), __ATOMIC_SEQ_CST)

/* Wait until *seq != old, at most timeout_ms (< 0: forever).  1 changed, 0 timed out. */
static inline int shm_wait(uint32_t *seq, uint32_t old, uint32_t *flag, int timeout_ms)
{
    struct timespec ts = { timeout_ms / 1000, (timeout_ms % 1000) * 1000000L };
    while (LOAD(seq) == old) {
        long r;
        STORE(flag, 1);
        r = LOAD(seq) == old ? syscall(SYS_futex, seq, FUTEX_WAIT, old,
                                       timeout_ms < 0 ? NULL : &ts, NULL, 0) : 0;
        STORE(flag, 0);
        if (r < 0 && errno == ETIMEDOUT) return LOAD(seq) != old;
    }
    return 1;
}

#define SPIN_MIN_NS 5000u
#define SPIN_MAX_NS 500000u

static inline uint64_t shm_now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

static inline void shm_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

#define SPIN_PROBE 256u         /* every 256th wait spins SPIN_MAX_NS: a short wait is found again */

static inline uint32_t spin_clamp(uint64_t ns)
{
    return (uint32_t)(ns < SPIN_MIN_NS ? SPIN_MIN_NS : ns > SPIN_MAX_NS ? SPIN_MAX_NS : ns);
}

#define YIELD_BUSY_NS 20000u    /* a yield that long: another task ran on this core */
#define BACKOFF_MIN 64u
#define BACKOFF_MAX 65536u

/* Poll *seq for a change for at most the budget (ns; 0 = not learned yet: SPIN_MAX_NS).  1 if
 * it changed: the budget grows to 4 times what that took if it was smaller (a caught wait never
 * shrinks it).  0 if not (the caller sleeps): the budget halves.  So where the other side is
 * slow, or cannot run because the cores are busy, the spin soon shrinks to SPIN_MIN_NS; the
 * periodic full-length probe notices when that changes.
 * The core is yielded every 16 polls (see the top).  If the answer is found after a yield and
 * was posted more than YIELD_BUSY_NS before (*their_posted, written by shm_post), the yield gave
 * this core to another task for a time slice while the answer waited: the cores are busy, and
 * spinning stops for the next `backoff` waits of this process (doubling each time, up to
 * BACKOFF_MAX), so that such a machine falls back to plain futex sleeps, which the scheduler
 * serves promptly (a waking sleeper preempts a busy task; a yield does not come back before the
 * busy task's slice ends).  A yield that took long while no answer came cost nothing. */
static inline int shm_spin(uint32_t *seq, uint32_t old, uint32_t *budget, uint64_t *their_posted)
{
    static uint32_t waits, skip_until, backoff = BACKOFF_MIN;
    uint32_t b = *budget ? *budget : SPIN_MAX_NS;
    uint32_t n = __atomic_add_fetch(&waits, 1, __ATOMIC_RELAXED);
    uint64_t limit = n % SPIN_PROBE == 0 ? SPIN_MAX_NS : b, t0, t1;
    if ((int32_t)(__atomic_load_n(&skip_until, __ATOMIC_RELAXED) - n) > 0) return 0;
    t0 = shm_now_ns();
    for (unsigned i = 1;; i++) {
        if (LOAD(seq) != old) {
            uint32_t want = spin_clamp(4 * (shm_now_ns() - t0));
            *budget = want > b ? want : b;
            return 1;
        }
        shm_relax();
        if (i & 15) continue;
        t1 = shm_now_ns();
        sched_yield();                   /* the other side may have been woken onto this core */
        if (LOAD(seq) != old && shm_now_ns() - LOAD(their_posted) > YIELD_BUSY_NS) {
            uint32_t k = __atomic_load_n(&backoff, __ATOMIC_RELAXED);
            __atomic_store_n(&skip_until, n + k, __ATOMIC_RELAXED);
            __atomic_store_n(&backoff, k < BACKOFF_MAX ? 2 * k : k, __ATOMIC_RELAXED);
            return 1;                    /* caught, but late: the yield kept this side away */
        }
        if (t1 - t0 >= limit) break;
    }
    *budget = spin_clamp(b / 2);
    return 0;
}

/* Publish: note the time in *my_posted, *seq += 1, wake the other side if it sleeps. */
static inline void shm_post(uint32_t *seq, uint32_t *flag, uint64_t *my_posted)
{
    STORE(my_posted, shm_now_ns());
    __atomic_add_fetch(seq, 1, __ATOMIC_SEQ_CST);
    if (LOAD(flag)) syscall(SYS_futex, seq, FUTEX_WAKE, 1, NULL, NULL, 0);
}

#endif
