/* pyinit_once.h - one lock for starting Python, shared by every loaded copy of the loader in
 * a process (see pyinit_once.c for the design).  Also compiled into tests/native/racehost.c,
 * which holds the lock itself to check that the loaders wait for it. */
#ifndef SHIPFMU_PYINIT_ONCE_H
#define SHIPFMU_PYINIT_ONCE_H
#include <stddef.h>

#define PYINIT_BUSY (-1)          /* another thread of this process holds the lock */
#define PYINIT_TIMEOUT (-2)       /* still busy when the wait ended */
#define PYINIT_UNAVAILABLE (-3)   /* no AF_UNIX socket could be made or bound (why says so) */
#define PYINIT_DEFAULT_TIMEOUT 120.0   /* seconds; SHIPFMU_PYINIT_TIMEOUT overrides */

/* Take the lock if it is free: a descriptor >= 0 (release it with shipfmu_pyinit_unlock), or
 * PYINIT_BUSY, or PYINIT_UNAVAILABLE with the reason in why. */
int shipfmu_pyinit_trylock(char *why, size_t cap);

/* Wait at most timeout seconds for the lock: a descriptor, PYINIT_TIMEOUT or
 * PYINIT_UNAVAILABLE (why says what happened). */
int shipfmu_pyinit_lock(double timeout, char *why, size_t cap);

void shipfmu_pyinit_unlock(int fd);

/* The wait of shipfmu_pyinit_lock: SHIPFMU_PYINIT_TIMEOUT (seconds, > 0) or the default. */
double shipfmu_pyinit_timeout(void);

#endif
