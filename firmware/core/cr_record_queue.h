/* Bounded FIFO of variable-length records in a caller-supplied byte ring. Used for the
 * command queue and the report queue; a record that does not fit is refused whole. */
#ifndef CR_RECORD_QUEUE_H
#define CR_RECORD_QUEUE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_record_queue {
  uint8_t *storage;
  uint16_t capacity;
  uint16_t head; /* next byte to read */
  uint16_t used;
  uint16_t records;
} cr_record_queue;

void cr_record_queue_init(cr_record_queue *q, uint8_t *storage, uint16_t capacity);
/* Returns 1 when stored, 0 when it did not fit (the queue is unchanged). */
int cr_record_queue_push(cr_record_queue *q, const uint8_t *record, uint16_t length);
/* Copies the oldest record to out (room for max bytes) and removes it; returns its
 * length, 0 when empty. A record longer than max is dropped and 0 returned. */
uint16_t cr_record_queue_pop(cr_record_queue *q, uint8_t *out, uint16_t max);
uint16_t cr_record_queue_free(const cr_record_queue *q);

#ifdef __cplusplus
}
#endif
#endif
