/* A simulated clock shared by the processes of one run, so a scenario can run faster
 * than real time (or as fast as the machine allows) with every part on the same time:
 * the console (`cairn run --speed`) creates the clock file and advances its time; each
 * cairn-robot started with --clock FILE:SLOT waits for the clock instead of sleeping and
 * says after each tick how far it has run. The console advances the clock only once every
 * robot has run every tick up to the current time, so a tick is never skipped, whatever
 * the machine's load, and a robot never runs ahead of what the console has taken in.
 *
 * The file is a memory-mapped sim_clock_shared; its words are read and written with
 * atomic operations, and the two counters are futex words on Linux (polling elsewhere).
 * This header is the one description of that layout, for the C robot and the C++ console. */
#ifndef SIM_CLOCK_H
#define SIM_CLOCK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_CLOCK_MAGIC 0x4B4C4343u /* "CCLK" */
#define SIM_CLOCK_VERSION 1u
#define SIM_CLOCK_SLOTS 64

enum sim_clock_slot_state { SIM_CLOCK_SLOT_FREE = 0, SIM_CLOCK_SLOT_RUNNING = 1, SIM_CLOCK_SLOT_ENDED = 2 };

typedef struct sim_clock_slot {
  int32_t robot_id;
  uint32_t state;  /* sim_clock_slot_state */
  int64_t done_ns; /* the robot has run every tick before this simulated time */
} sim_clock_slot;

typedef struct sim_clock_shared {
  uint32_t magic;
  uint32_t version;
  uint32_t generation; /* bumped at every advance (the robots wait on it) */
  uint32_t progress;   /* bumped by a robot after each tick and at attach and end (the console waits on it) */
  uint32_t stopped;    /* 1: the run is over; robots stop waiting */
  uint32_t reserved;
  int64_t origin_unix_ms; /* the Unix time simulated time 0 stands for */
  int64_t now_ns;         /* simulated time since the origin */
  sim_clock_slot slot_table[SIM_CLOCK_SLOTS];
} sim_clock_shared;

typedef struct sim_clock {
  sim_clock_shared *shared; /* NULL: not open */
  int slot;                 /* the robot's slot, -1 for the console */
} sim_clock;

/* The console: creates (or truncates) the file with time 0 standing for origin_unix_ms.
 * Returns 0, or -1 with a one-line reason. */
int sim_clock_create(sim_clock *clock, const char *path, int64_t origin_unix_ms, char *error, size_t error_size);
/* A robot: maps an existing clock file and takes slot `slot` (0..SIM_CLOCK_SLOTS-1) as
 * running, done up to the current time. Returns 0, or -1 with a one-line reason. */
int sim_clock_attach(sim_clock *clock, const char *path, int slot, int robot_id, char *error, size_t error_size);
/* A robot marks its slot ended (the console stops waiting for it); both unmap. */
void sim_clock_close(sim_clock *clock);

int64_t sim_clock_now_ns(const sim_clock *clock);
int64_t sim_clock_origin_unix_ms(const sim_clock *clock);
/* The console: sets the time (never backwards) and wakes the robots. */
void sim_clock_advance(sim_clock *clock, int64_t now_ns);
/* The console: the run is over; robots waiting return. */
void sim_clock_stop(sim_clock *clock);
int sim_clock_stopped(const sim_clock *clock);

/* A robot: waits until the time reaches t_ns. 1: reached; 0: timeout_ms passed; -1: stopped. */
int sim_clock_wait_until(const sim_clock *clock, int64_t t_ns, int timeout_ms);
/* A robot: it has run every tick before done_ns. */
void sim_clock_report(sim_clock *clock, int64_t done_ns);

/* The console: the progress counter, and a wait until it differs from `seen` (or timeout). */
uint32_t sim_clock_progress(const sim_clock *clock);
void sim_clock_wait_progress(const sim_clock *clock, uint32_t seen, int timeout_ms);
/* The console: a slot's state and how far its robot has run. */
uint32_t sim_clock_slot_state(const sim_clock *clock, int slot);
int64_t sim_clock_slot_done_ns(const sim_clock *clock, int slot);

#ifdef __cplusplus
}
#endif

#endif
