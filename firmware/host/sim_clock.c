#include "sim_clock.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <linux/futex.h>
#include <sys/syscall.h>
#endif

#define LOAD32(p) __atomic_load_n((p), __ATOMIC_ACQUIRE)
#define LOAD64(p) __atomic_load_n((p), __ATOMIC_ACQUIRE)
#define STORE32(p, v) __atomic_store_n((p), (v), __ATOMIC_RELEASE)
#define STORE64(p, v) __atomic_store_n((p), (v), __ATOMIC_RELEASE)

static int fail(char *error, size_t size, const char *what, const char *path) {
  snprintf(error, size, "%s %s: %s", what, path, strerror(errno));
  return -1;
}

/* Waits while *word == seen, at most timeout_ms (shared futex: across processes). */
static void wait_word(uint32_t *word, uint32_t seen, int timeout_ms) {
  struct timespec t;
  t.tv_sec = timeout_ms / 1000;
  t.tv_nsec = (long)(timeout_ms % 1000) * 1000000L;
#ifdef __linux__
  syscall(SYS_futex, word, FUTEX_WAIT, seen, &t, NULL, 0);
#else
  if (LOAD32(word) == seen) {
    t.tv_sec = 0;
    t.tv_nsec = 100000L;
    nanosleep(&t, NULL);
  }
#endif
}

static void bump_and_wake(uint32_t *word) {
  __atomic_add_fetch(word, 1u, __ATOMIC_ACQ_REL);
#ifdef __linux__
  syscall(SYS_futex, word, FUTEX_WAKE, 0x7fffffff, NULL, NULL, 0);
#endif
}

static sim_clock_shared *map_file(int fd) {
  void *p = mmap(NULL, sizeof(sim_clock_shared), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  return p == MAP_FAILED ? NULL : (sim_clock_shared *)p;
}

int sim_clock_create(sim_clock *clock, const char *path, int64_t origin_unix_ms, char *error, size_t error_size) {
  int fd;
  sim_clock_shared *shared;
  clock->shared = NULL;
  clock->slot = -1;
  fd = open(path, O_RDWR | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) return fail(error, error_size, "cannot create the clock file", path);
  if (ftruncate(fd, (off_t)sizeof(sim_clock_shared)) != 0) {
    close(fd);
    return fail(error, error_size, "cannot size the clock file", path);
  }
  shared = map_file(fd);
  close(fd);
  if (!shared) return fail(error, error_size, "cannot map the clock file", path);
  memset(shared, 0, sizeof *shared);
  shared->version = SIM_CLOCK_VERSION;
  shared->origin_unix_ms = origin_unix_ms;
  STORE32(&shared->magic, SIM_CLOCK_MAGIC); /* last: a robot attaching sees a whole header */
  clock->shared = shared;
  return 0;
}

int sim_clock_attach(sim_clock *clock, const char *path, int slot, int robot_id, char *error, size_t error_size) {
  int fd;
  struct stat st;
  sim_clock_shared *shared;
  clock->shared = NULL;
  clock->slot = -1;
  if (slot < 0 || slot >= SIM_CLOCK_SLOTS) {
    snprintf(error, error_size, "clock slot %d is outside 0..%d", slot, SIM_CLOCK_SLOTS - 1);
    return -1;
  }
  fd = open(path, O_RDWR);
  if (fd < 0) return fail(error, error_size, "cannot open the clock file", path);
  if (fstat(fd, &st) != 0 || st.st_size < (off_t)sizeof(sim_clock_shared)) {
    close(fd);
    snprintf(error, error_size, "%s is not a clock file (%ld bytes, %lu expected)", path, (long)st.st_size,
             (unsigned long)sizeof(sim_clock_shared));
    return -1;
  }
  shared = map_file(fd);
  close(fd);
  if (!shared) return fail(error, error_size, "cannot map the clock file", path);
  if (LOAD32(&shared->magic) != SIM_CLOCK_MAGIC || shared->version != SIM_CLOCK_VERSION) {
    munmap(shared, sizeof *shared);
    snprintf(error, error_size, "%s is not a clock file of version %u", path, SIM_CLOCK_VERSION);
    return -1;
  }
  shared->slot_table[slot].robot_id = robot_id;
  STORE64(&shared->slot_table[slot].done_ns, LOAD64(&shared->now_ns));
  STORE32(&shared->slot_table[slot].state, (uint32_t)SIM_CLOCK_SLOT_RUNNING);
  clock->shared = shared;
  clock->slot = slot;
  bump_and_wake(&shared->progress);
  return 0;
}

void sim_clock_close(sim_clock *clock) {
  if (!clock->shared) return;
  if (clock->slot >= 0) {
    STORE32(&clock->shared->slot_table[clock->slot].state, (uint32_t)SIM_CLOCK_SLOT_ENDED);
    bump_and_wake(&clock->shared->progress);
  }
  munmap(clock->shared, sizeof *clock->shared);
  clock->shared = NULL;
}

int64_t sim_clock_now_ns(const sim_clock *clock) { return LOAD64(&clock->shared->now_ns); }
int64_t sim_clock_origin_unix_ms(const sim_clock *clock) { return clock->shared->origin_unix_ms; }

void sim_clock_advance(sim_clock *clock, int64_t now_ns) {
  if (now_ns <= LOAD64(&clock->shared->now_ns)) return;
  STORE64(&clock->shared->now_ns, now_ns);
  bump_and_wake(&clock->shared->generation);
}

void sim_clock_stop(sim_clock *clock) {
  STORE32(&clock->shared->stopped, 1u);
  bump_and_wake(&clock->shared->generation);
}

int sim_clock_stopped(const sim_clock *clock) { return LOAD32(&clock->shared->stopped) != 0; }

int sim_clock_wait_until(const sim_clock *clock, int64_t t_ns, int timeout_ms) {
  sim_clock_shared *s = clock->shared;
  struct timespec start, now;
  clock_gettime(CLOCK_MONOTONIC, &start);
  for (;;) {
    /* The generation is read before the time: an advance between the two wakes the wait. */
    const uint32_t generation = LOAD32(&s->generation);
    long waited_ms;
    if (LOAD32(&s->stopped)) return -1;
    if (LOAD64(&s->now_ns) >= t_ns) return 1;
    clock_gettime(CLOCK_MONOTONIC, &now);
    waited_ms = (long)(now.tv_sec - start.tv_sec) * 1000L + (now.tv_nsec - start.tv_nsec) / 1000000L;
    if (waited_ms >= timeout_ms) return 0;
    wait_word(&s->generation, generation, (int)(timeout_ms - waited_ms));
  }
}

void sim_clock_report(sim_clock *clock, int64_t done_ns) {
  STORE64(&clock->shared->slot_table[clock->slot].done_ns, done_ns);
  bump_and_wake(&clock->shared->progress);
}

uint32_t sim_clock_progress(const sim_clock *clock) { return LOAD32(&clock->shared->progress); }

void sim_clock_wait_progress(const sim_clock *clock, uint32_t seen, int timeout_ms) {
  wait_word(&clock->shared->progress, seen, timeout_ms);
}

uint32_t sim_clock_slot_state(const sim_clock *clock, int slot) { return LOAD32(&clock->shared->slot_table[slot].state); }

int64_t sim_clock_slot_done_ns(const sim_clock *clock, int slot) { return LOAD64(&clock->shared->slot_table[slot].done_ns); }
