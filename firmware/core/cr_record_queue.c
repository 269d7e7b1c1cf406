#include "cr_record_queue.h"

#define LENGTH_PREFIX 2u

void cr_record_queue_init(cr_record_queue *q, uint8_t *storage, uint16_t capacity) {
  q->storage = storage;
  q->capacity = capacity;
  q->head = 0;
  q->used = 0;
  q->records = 0;
}

uint16_t cr_record_queue_free(const cr_record_queue *q) { return (uint16_t)(q->capacity - q->used); }

static void put_byte(cr_record_queue *q, uint8_t b) {
  uint16_t tail = (uint16_t)((q->head + q->used) % q->capacity);
  q->storage[tail] = b;
  q->used++;
}

static uint8_t take_byte(cr_record_queue *q) {
  uint8_t b = q->storage[q->head];
  q->head = (uint16_t)((q->head + 1u) % q->capacity);
  q->used--;
  return b;
}

int cr_record_queue_push(cr_record_queue *q, const uint8_t *record, uint16_t length) {
  uint16_t i;
  if ((uint32_t)length + LENGTH_PREFIX > cr_record_queue_free(q)) return 0;
  put_byte(q, (uint8_t)(length & 0xFFu));
  put_byte(q, (uint8_t)(length >> 8));
  for (i = 0; i < length; ++i) put_byte(q, record[i]);
  q->records++;
  return 1;
}

uint16_t cr_record_queue_pop(cr_record_queue *q, uint8_t *out, uint16_t max) {
  uint16_t length, i;
  if (q->records == 0) return 0;
  length = take_byte(q);
  length = (uint16_t)(length | (uint16_t)(take_byte(q) << 8));
  for (i = 0; i < length; ++i) {
    uint8_t b = take_byte(q);
    if (i < max) out[i] = b;
  }
  q->records--;
  return length <= max ? length : 0;
}
