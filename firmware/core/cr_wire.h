/* Little-endian byte writer and reader. They never run past their buffer: an
 * overflow or underflow is latched in a flag that the caller checks once at the end. */
#ifndef CR_WIRE_H
#define CR_WIRE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_writer {
  uint8_t *buf;
  uint16_t capacity;
  uint16_t length;
  uint8_t overflow;
} cr_writer;

typedef struct cr_reader {
  const uint8_t *buf;
  uint16_t length;
  uint16_t position;
  uint8_t underflow;
} cr_reader;

void cr_writer_init(cr_writer *w, uint8_t *buf, uint16_t capacity);
void cr_put_u8(cr_writer *w, uint8_t v);
void cr_put_u16(cr_writer *w, uint16_t v);
void cr_put_u32(cr_writer *w, uint32_t v);
void cr_put_f32(cr_writer *w, float v);

void cr_reader_init(cr_reader *r, const uint8_t *buf, uint16_t length);
uint16_t cr_reader_remaining(const cr_reader *r);
uint8_t cr_get_u8(cr_reader *r);
uint16_t cr_get_u16(cr_reader *r);
uint32_t cr_get_u32(cr_reader *r);
float cr_get_f32(cr_reader *r);

#ifdef __cplusplus
}
#endif
#endif
