#include "cr_frame.h"

#include <string.h>

#include "cr_config.h"

uint8_t cr_checksum(const uint8_t *bytes, uint16_t n) {
  uint8_t sum = 0;
  uint16_t i;
  for (i = 0; i < n; ++i) sum = (uint8_t)(sum + bytes[i]);
  return sum;
}

uint16_t cr_frame_build(uint8_t *out, uint8_t header, uint8_t dst, uint8_t src, uint8_t type, const uint8_t *payload,
                        uint16_t payload_length) {
  uint16_t frame_length = (uint16_t)(payload_length + CR_FRAME_OVERHEAD);
  if (payload_length > CR_MAX_PAYLOAD) return 0;
  out[0] = header;
  out[1] = header;
  out[2] = dst;
  out[3] = (uint8_t)(payload_length + 2u);
  out[4] = src;
  out[5] = type;
  if (payload_length > 0) memcpy(out + 6, payload, payload_length);
  out[frame_length - 1u] = cr_checksum(out + 2, (uint16_t)(payload_length + 4u));
  return frame_length;
}

void cr_framer_init(cr_framer *f, uint8_t header, uint8_t own_id) {
  memset(f, 0, sizeof *f);
  f->header = header;
  f->own_id = own_id;
}

static void drop_front(cr_framer *f, uint16_t n) {
  memmove(f->buf, f->buf + n, (size_t)(f->length - n));
  f->length = (uint16_t)(f->length - n);
}

/* Examines the buffer from its start. Returns 1 when it consumed bytes and should be
 * called again, 0 when it needs more input. */
static int parse_step(cr_framer *f, cr_packet_handler handler, void *context) {
  uint8_t dst, size;
  uint16_t frame_length;
  if (f->length == 0) return 0;
  if (f->buf[0] != f->header || (f->length >= 2 && f->buf[1] != f->header)) {
    f->stats.garbage++;
    drop_front(f, 1);
    return 1;
  }
  if (f->length < 4) return 0;
  dst = f->buf[2];
  size = f->buf[3];
  if (size < 2) {
    /* Resume one byte after the header's first byte so a frame inside survives. */
    f->stats.bad_size++;
    drop_front(f, 1);
    return 1;
  }
  frame_length = (uint16_t)(size + 5u);
  if (f->length < frame_length) return 0;
  if (cr_checksum(f->buf + 2, (uint16_t)(size + 2u)) != f->buf[frame_length - 1u]) {
    f->stats.bad_checksum++;
    drop_front(f, 1);
    return 1;
  }
  /* A valid frame for another device is skipped whole: its payload is not ours to scan. */
  if (!f->accept_all && dst != f->own_id && dst != CR_BROADCAST_ID) {
    f->stats.wrong_destination++;
    drop_front(f, frame_length);
    return 1;
  }
  {
    cr_packet packet;
    packet.dst = dst;
    packet.src = f->buf[4];
    packet.type = f->buf[5];
    packet.payload_length = (uint8_t)(size - 2u);
    packet.payload = f->buf + 6;
    f->stats.accepted++;
    if (handler) handler(context, &packet);
  }
  drop_front(f, frame_length);
  return 1;
}

void cr_framer_feed(cr_framer *f, const uint8_t *bytes, size_t n, cr_packet_handler handler, void *context) {
  size_t i;
  for (i = 0; i < n; ++i) {
    /* The buffer never fills: a full frame is consumed as soon as it is complete. */
    f->buf[f->length++] = bytes[i];
    while (parse_step(f, handler, context)) {}
  }
}

void cr_framer_resync(cr_framer *f, cr_packet_handler handler, void *context) {
  while (f->length > 0) {
    f->stats.truncated++;
    drop_front(f, 1);
    while (parse_step(f, handler, context)) {}
  }
}

void cr_framer_idle(cr_framer *f, uint32_t now_ms, cr_packet_handler handler, void *context) {
  /* Unsigned difference: the millisecond clock may wrap. */
  if (f->length > 0 && (uint32_t)(now_ms - f->last_byte_ms) >= CR_FRAMER_GAP_MS) cr_framer_resync(f, handler, context);
}

void cr_framer_feed_at(cr_framer *f, uint32_t now_ms, const uint8_t *bytes, size_t n, cr_packet_handler handler, void *context) {
  cr_framer_idle(f, now_ms, handler, context);
  if (n > 0) f->last_byte_ms = now_ms;
  cr_framer_feed(f, bytes, n, handler, context);
}
