/* Frame builder and streaming receiver (framer) for the packet protocol (SPEC §2). */
#ifndef CR_FRAME_H
#define CR_FRAME_H

#include <stddef.h>
#include <stdint.h>

#include "cr_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sum mod 256 of dst .. last payload byte. */
uint8_t cr_checksum(const uint8_t *bytes, uint16_t n);

/* Writes a whole frame to out (room for CR_MAX_FRAME bytes) and returns its length,
 * or 0 when the payload is longer than CR_MAX_PAYLOAD. header is CR_HEADER_REPORT or
 * CR_HEADER_COMMAND. */
uint16_t cr_frame_build(uint8_t *out, uint8_t header, uint8_t dst, uint8_t src, uint8_t type, const uint8_t *payload,
                        uint16_t payload_length);

typedef struct cr_packet {
  uint8_t dst;
  uint8_t src;
  uint8_t type;
  uint8_t payload_length;
  const uint8_t *payload; /* valid only during the handler call */
} cr_packet;

typedef void (*cr_packet_handler)(void *context, const cr_packet *packet);

typedef struct cr_framer_stats {
  uint32_t accepted;
  uint32_t bad_checksum;
  uint32_t bad_size;
  uint32_t wrong_destination;
  uint32_t garbage; /* bytes skipped while looking for a header */
} cr_framer_stats;

typedef struct cr_framer {
  uint8_t header;     /* the header byte this receiver looks for */
  uint8_t own_id;     /* accepted besides broadcast 0 */
  uint8_t accept_all; /* sniffing: take every destination */
  uint16_t length;    /* bytes held in buf */
  uint8_t buf[CR_MAX_FRAME];
  cr_framer_stats stats;
} cr_framer;

void cr_framer_init(cr_framer *f, uint8_t header, uint8_t own_id);

/* Feeds bytes in any chunking; handler runs once per accepted frame. */
void cr_framer_feed(cr_framer *f, const uint8_t *bytes, size_t n, cr_packet_handler handler, void *context);

#ifdef __cplusplus
}
#endif
#endif
