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
  uint32_t garbage;   /* bytes skipped while looking for a header */
  uint32_t truncated; /* incomplete frames abandoned after an inter-byte gap or at a datagram's end */
} cr_framer_stats;

typedef struct cr_framer {
  uint8_t header;        /* the header byte this receiver looks for */
  uint8_t own_id;        /* accepted besides broadcast 0 */
  uint8_t accept_all;    /* sniffing: take every destination */
  uint16_t length;       /* bytes held in buf */
  uint32_t last_byte_ms; /* when the newest byte in buf arrived (cr_framer_feed_at) */
  uint8_t buf[CR_MAX_FRAME];
  cr_framer_stats stats;
} cr_framer;

void cr_framer_init(cr_framer *f, uint8_t header, uint8_t own_id);

/* Feeds bytes in any chunking; handler runs once per accepted frame. Without a time it
 * never gives up on an incomplete frame: for a stream without gaps (a file, a log). */
void cr_framer_feed(cr_framer *f, const uint8_t *bytes, size_t n, cr_packet_handler handler, void *context);
/* cr_framer_feed for a live link: bytes that arrived at now_ms. An incomplete frame
 * older than CR_FRAMER_GAP_MS is abandoned first (cr_framer_resync). */
void cr_framer_feed_at(cr_framer *f, uint32_t now_ms, const uint8_t *bytes, size_t n, cr_packet_handler handler, void *context);
/* Call regularly on a live link: when no byte arrived for CR_FRAMER_GAP_MS, the
 * incomplete frame in the buffer is abandoned (cr_framer_resync), so a stray header
 * cannot hold back the frames behind it until its claimed size has arrived. */
void cr_framer_idle(cr_framer *f, uint32_t now_ms, cr_packet_handler handler, void *context);
/* Abandons the incomplete frame: counts it in stats.truncated, drops its first byte and
 * scans the rest again, so every complete frame inside it is still delivered; repeats
 * until the buffer is empty. Also the end of a datagram: frames never span two. */
void cr_framer_resync(cr_framer *f, cr_packet_handler handler, void *context);

#ifdef __cplusplus
}
#endif
#endif
