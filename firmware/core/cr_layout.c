#include "cr_layout.h"

#include <string.h>

uint8_t cr_type_size(uint8_t type) {
  switch (type) {
    case CR_T_U8:
    case CR_T_I8: return 1;
    case CR_T_U16:
    case CR_T_I16: return 2;
    case CR_T_U32:
    case CR_T_I32:
    case CR_T_F32: return 4;
    default: return 0;
  }
}

/* Members are copied with memcpy so a packed or odd offset never faults on the MCU. */
static void encode_scalar(uint8_t type, const uint8_t *member, cr_writer *w) {
  switch (type) {
    case CR_T_U8:
    case CR_T_I8: cr_put_u8(w, *member); break;
    case CR_T_U16:
    case CR_T_I16: {
      uint16_t v;
      memcpy(&v, member, sizeof v);
      cr_put_u16(w, v);
      break;
    }
    case CR_T_U32:
    case CR_T_I32: {
      uint32_t v;
      memcpy(&v, member, sizeof v);
      cr_put_u32(w, v);
      break;
    }
    case CR_T_F32: {
      float v;
      memcpy(&v, member, sizeof v);
      cr_put_f32(w, v);
      break;
    }
    default: break;
  }
}

/* Wire bytes of one element of f (a group: the sum of its members). */
static uint16_t wire_element_size(const cr_field *f) {
  uint16_t size = 0;
  uint8_t i;
  if (f->type != CR_T_GROUP) return cr_type_size(f->type);
  for (i = 0; i < f->group_count; ++i) size = (uint16_t)(size + cr_type_size(f->group[i].type));
  return size;
}

static uint16_t element_count(const cr_field *f, const uint8_t *base) {
  if (f->count_mode == CR_COUNT_FIELD) return base[f->count_offset];
  if (f->count_mode == CR_COUNT_REST) {
    uint16_t n;
    memcpy(&n, base + f->count_offset, sizeof n);
    return n;
  }
  return 1;
}

static void encode_fields(const cr_field *fields, uint8_t count, const uint8_t *base, cr_writer *w) {
  uint8_t i;
  for (i = 0; i < count; ++i) {
    const cr_field *f = &fields[i];
    uint16_t n = element_count(f, base);
    uint16_t k;
    if (n > f->max_count && f->count_mode != CR_COUNT_ONE) n = f->max_count;
    for (k = 0; k < n; ++k) {
      const uint8_t *member = base + f->offset + (uint32_t)k * f->stride;
      if (f->type == CR_T_GROUP)
        encode_fields(f->group, f->group_count, member, w);
      else
        encode_scalar(f->type, member, w);
    }
  }
}

void cr_layout_encode(const cr_layout *layout, const void *src, cr_writer *w) {
  encode_fields(layout->fields, layout->count, (const uint8_t *)src, w);
}

/* Reads one value into the member and reports whether it lies in the field's range.
 * A signed member takes the bytes of the unsigned value (fixed-width types are two's
 * complement); only the range check needs the sign. */
static int decode_scalar(const cr_field *f, cr_reader *r, uint8_t *member) {
  int32_t raw = 0;
  switch (f->type) {
    case CR_T_U8:
    case CR_T_I8: {
      uint8_t v = cr_get_u8(r);
      *member = v;
      raw = f->type == CR_T_I8 ? (int32_t)(int8_t)v : (int32_t)v;
      break;
    }
    case CR_T_U16:
    case CR_T_I16: {
      uint16_t v = cr_get_u16(r);
      memcpy(member, &v, sizeof v);
      raw = f->type == CR_T_I16 ? (int32_t)(int16_t)v : (int32_t)v;
      break;
    }
    case CR_T_U32:
    case CR_T_I32: {
      uint32_t v = cr_get_u32(r);
      memcpy(member, &v, sizeof v);
      /* No u32 field has a range; compare as signed only when it fits. */
      if (f->type == CR_T_U32 && f->has_range && v > 0x7FFFFFFFul) return 0;
      raw = (int32_t)v;
      break;
    }
    case CR_T_F32: {
      float v = cr_get_f32(r);
      memcpy(member, &v, sizeof v);
      if (v != v) return 0; /* NaN is never a valid setting */
      if (f->has_range) return v >= f->f_min && v <= f->f_max;
      return 1;
    }
    default: return 0;
  }
  if (f->has_range) return raw >= f->raw_min && raw <= f->raw_max;
  return 1;
}

static cr_decode_status decode_fields(const cr_field *fields, uint8_t count, cr_reader *r, uint8_t *base) {
  cr_decode_status status = CR_DECODE_OK;
  uint8_t i;
  for (i = 0; i < count; ++i) {
    const cr_field *f = &fields[i];
    uint16_t n = 1;
    uint16_t k;
    if (f->count_mode == CR_COUNT_FIELD) {
      n = base[f->count_offset];
      if (n > f->max_count) return CR_DECODE_BAD_PAYLOAD;
    } else if (f->count_mode == CR_COUNT_REST) {
      uint16_t size = wire_element_size(f);
      uint16_t rest = cr_reader_remaining(r);
      if (size == 0 || rest % size != 0 || rest / size > f->max_count) return CR_DECODE_BAD_PAYLOAD;
      n = (uint16_t)(rest / size);
      memcpy(base + f->count_offset, &n, sizeof n);
    }
    for (k = 0; k < n; ++k) {
      uint8_t *member = base + f->offset + (uint32_t)k * f->stride;
      if (f->type == CR_T_GROUP) {
        cr_decode_status s = decode_fields(f->group, f->group_count, r, member);
        if (s == CR_DECODE_BAD_PAYLOAD) return s;
        if (s != CR_DECODE_OK) status = s;
      } else if (!decode_scalar(f, r, member)) {
        status = CR_DECODE_OUT_OF_RANGE;
      }
    }
    if (r->underflow) return CR_DECODE_BAD_PAYLOAD;
  }
  return status;
}

cr_decode_status cr_layout_decode(const cr_layout *layout, cr_reader *r, void *dst) {
  return decode_fields(layout->fields, layout->count, r, (uint8_t *)dst);
}
