#include "cr_wire.h"

#include <string.h>

void cr_writer_init(cr_writer *w, uint8_t *buf, uint16_t capacity) {
  w->buf = buf;
  w->capacity = capacity;
  w->length = 0;
  w->overflow = 0;
}

void cr_put_u8(cr_writer *w, uint8_t v) {
  if (w->length >= w->capacity) {
    w->overflow = 1;
    return;
  }
  w->buf[w->length++] = v;
}

void cr_put_u16(cr_writer *w, uint16_t v) {
  cr_put_u8(w, (uint8_t)(v & 0xFFu));
  cr_put_u8(w, (uint8_t)(v >> 8));
}

void cr_put_u32(cr_writer *w, uint32_t v) {
  cr_put_u16(w, (uint16_t)(v & 0xFFFFu));
  cr_put_u16(w, (uint16_t)(v >> 16));
}

void cr_put_f32(cr_writer *w, float v) {
  /* IEEE 754 single precision, sent little-endian like the integers. */
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  cr_put_u32(w, bits);
}

void cr_reader_init(cr_reader *r, const uint8_t *buf, uint16_t length) {
  r->buf = buf;
  r->length = length;
  r->position = 0;
  r->underflow = 0;
}

uint16_t cr_reader_remaining(const cr_reader *r) { return (uint16_t)(r->length - r->position); }

uint8_t cr_get_u8(cr_reader *r) {
  if (r->position >= r->length) {
    r->underflow = 1;
    return 0;
  }
  return r->buf[r->position++];
}

uint16_t cr_get_u16(cr_reader *r) {
  uint16_t lo = cr_get_u8(r);
  uint16_t hi = cr_get_u8(r);
  return (uint16_t)(lo | (uint16_t)(hi << 8));
}

uint32_t cr_get_u32(cr_reader *r) {
  uint32_t lo = cr_get_u16(r);
  uint32_t hi = cr_get_u16(r);
  return lo | (hi << 16);
}

float cr_get_f32(cr_reader *r) {
  uint32_t bits = cr_get_u32(r);
  float v;
  memcpy(&v, &bits, sizeof v);
  return v;
}
