/* A link's latency and jitter for the virtual robot (issue 16: device time is exercised only
 * when reports arrive late by a varying amount). Bytes the firmware writes are held and
 * handed to the transport `latency ± jitter` ms later (uniform, seeded), in the order they
 * were written: a serial radio or a TCP stream never reorders, so neither does this. Times
 * are the robot's ticks (simulated time on a shared clock). */
#ifndef LINK_DELAY_H
#define LINK_DELAY_H

#include <stddef.h>
#include <stdint.h>

#include "transport.h"

typedef struct link_delay_chunk {
  uint64_t release_ms;
  size_t size;
  uint8_t *bytes;
} link_delay_chunk;

typedef struct link_delay {
  unsigned latency_ms, jitter_ms;
  uint64_t rng;    /* xorshift64 state */
  uint64_t now_ms; /* the tick the writes belong to */
  uint64_t last_release_ms;
  link_delay_chunk *chunks;
  size_t count, capacity, head; /* FIFO: chunks[head..count) wait */
  size_t held;                  /* bytes waiting */
  size_t dropped_bytes;         /* over the bound: a radio's buffer overflows too */
  transport *link;
} link_delay;

/* latency 0 and jitter 0: every write goes straight through. */
void link_delay_init(link_delay *d, transport *link, unsigned latency_ms, unsigned jitter_ms, uint64_t seed);
/* Takes the firmware's bytes of the current tick (all of them: returns n). */
size_t link_delay_write(link_delay *d, const uint8_t *bytes, size_t n);
/* The tick's time; hands the transport every chunk due by then. */
void link_delay_advance(link_delay *d, uint64_t now_ms);
void link_delay_free(link_delay *d);

#endif
