#include "link_delay.h"

#include <stdlib.h>
#include <string.h>

/* Held at most this much: a console that stopped reading must not grow the robot. */
#define LINK_DELAY_MAX_BYTES (1u << 20)

static uint64_t next_random(link_delay *d) {
  uint64_t x = d->rng;
  x ^= x << 13;
  x ^= x >> 7;
  x ^= x << 17;
  return d->rng = x;
}

void link_delay_init(link_delay *d, transport *link, unsigned latency_ms, unsigned jitter_ms, uint64_t seed) {
  memset(d, 0, sizeof *d);
  d->link = link;
  d->latency_ms = latency_ms;
  d->jitter_ms = jitter_ms > latency_ms ? latency_ms : jitter_ms; /* never earlier than sent */
  d->rng = seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  if (!d->rng) d->rng = 1;
}

size_t link_delay_write(link_delay *d, const uint8_t *bytes, size_t n) {
  link_delay_chunk *c;
  uint64_t release;
  if (d->latency_ms == 0 && d->jitter_ms == 0) return transport_write(d->link, bytes, n);
  if (d->held + n > LINK_DELAY_MAX_BYTES) {
    d->dropped_bytes += n;
    return n;
  }
  if (d->head > 0 && d->head == d->count) d->head = d->count = 0;
  if (d->count == d->capacity) {
    size_t capacity = d->capacity ? 2 * d->capacity : 64;
    link_delay_chunk *grown;
    if (d->head > 0) { /* reuse the front before growing */
      memmove(d->chunks, d->chunks + d->head, (d->count - d->head) * sizeof *d->chunks);
      d->count -= d->head;
      d->head = 0;
    }
    if (d->count == d->capacity) {
      grown = (link_delay_chunk *)realloc(d->chunks, capacity * sizeof *grown);
      if (!grown) {
        d->dropped_bytes += n;
        return n;
      }
      d->chunks = grown;
      d->capacity = capacity;
    }
  }
  c = &d->chunks[d->count];
  c->bytes = (uint8_t *)malloc(n);
  if (!c->bytes) {
    d->dropped_bytes += n;
    return n;
  }
  memcpy(c->bytes, bytes, n);
  c->size = n;
  d->held += n;
  release = d->now_ms + d->latency_ms;
  if (d->jitter_ms) release = release - d->jitter_ms + next_random(d) % (2u * d->jitter_ms + 1u);
  if (release < d->last_release_ms) release = d->last_release_ms; /* in order */
  c->release_ms = d->last_release_ms = release;
  d->count++;
  return n;
}

void link_delay_advance(link_delay *d, uint64_t now_ms) {
  d->now_ms = now_ms;
  while (d->head < d->count && d->chunks[d->head].release_ms <= now_ms) {
    link_delay_chunk *c = &d->chunks[d->head++];
    transport_write(d->link, c->bytes, c->size);
    d->held -= c->size;
    free(c->bytes);
    c->bytes = NULL;
  }
}

void link_delay_free(link_delay *d) {
  size_t i;
  for (i = d->head; i < d->count; ++i) free(d->chunks[i].bytes);
  free(d->chunks);
  memset(d, 0, sizeof *d);
}
