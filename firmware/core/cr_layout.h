/* Payload layouts as data: each packet's fields (name, wire type, power-of-ten scale,
 * allowed raw range) with the offset of the C struct member that holds the raw value.
 * One generic codec encodes and validates every packet. The tables of the modules and
 * packets are generated from resources/protocol/cairn-robot.json at build time
 * (firmware/tools/layout_tables.py writes cr_layout_tables.{h,c} with the macros below);
 * only the general settings are written by hand (cr_modules.c). */
#ifndef CR_LAYOUT_H
#define CR_LAYOUT_H

#include <stddef.h>
#include <stdint.h>

#include "cr_wire.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum cr_type {
  CR_T_U8,
  CR_T_I8,
  CR_T_U16,
  CR_T_I16,
  CR_T_U32,
  CR_T_I32,
  CR_T_F32,
  CR_T_GROUP /* a count-driven array of structs, e.g. the Waypoints "waypoint" */
} cr_type;

typedef enum cr_count_mode {
  CR_COUNT_ONE,   /* a single value */
  CR_COUNT_FIELD, /* an array whose length is an earlier u8 field of the packet */
  CR_COUNT_REST   /* an array filling the rest of the payload (laser ranges, depth points) */
} cr_count_mode;

typedef struct cr_field {
  const char *name;
  uint8_t type;
  uint8_t count_mode;
  uint8_t has_range;
  int8_t scale_exp10;    /* engineering value = raw * 10^scale_exp10 */
  uint16_t offset;       /* offsetof the member in the packet's struct */
  uint16_t member_size;  /* sizeof one member (element), checked by the tests */
  uint16_t max_count;    /* arrays: capacity of the member */
  uint16_t stride;       /* arrays: bytes between elements in the struct */
  uint16_t count_offset; /* COUNT_FIELD: the u8 count member; COUNT_REST: a u16 member */
  int32_t raw_min, raw_max;
  float f_min, f_max;
  const struct cr_field *group; /* CR_T_GROUP: the element's fields */
  uint8_t group_count;
} cr_field;

typedef struct cr_layout {
  const char *name;
  const cr_field *fields;
  uint8_t count;
} cr_layout;

/* A packet's layout by frame header (CR_HEADER_REPORT or CR_HEADER_COMMAND) and type. */
typedef struct cr_packet_entry {
  uint8_t header;
  uint8_t type;
  const cr_layout *layout;
} cr_packet_entry;

typedef enum cr_decode_status { CR_DECODE_OK = 0, CR_DECODE_BAD_PAYLOAD, CR_DECODE_OUT_OF_RANGE } cr_decode_status;

uint8_t cr_type_size(uint8_t type);

/* Appends the raw members of src to w (w->overflow set when they do not fit). */
void cr_layout_encode(const cr_layout *layout, const void *src, cr_writer *w);

/* Reads the layout's fields from r into dst. Ranges are checked on every field; an
 * out-of-range value makes the result CR_DECODE_OUT_OF_RANGE but decoding goes on, so
 * a malformed length is still reported as CR_DECODE_BAD_PAYLOAD. dst may be written
 * even on failure: decode into a scratch copy. Trailing bytes are left in r. */
cr_decode_status cr_layout_decode(const cr_layout *layout, cr_reader *r, void *dst);

#define CR_MEMBER_SIZE(st, m) ((uint16_t)sizeof(((st *)0)->m))
#define CR_ELEMENT_SIZE(st, m) ((uint16_t)sizeof(((st *)0)->m[0]))
#define CR_ARRAY_LENGTH(st, m) ((uint16_t)(sizeof(((st *)0)->m) / sizeof(((st *)0)->m[0])))

/* Table helpers. exp is the scale as a power of ten (0 when unscaled). */
#define CR_FIELD(st, m, nm, t, exp)                                                                   \
  {                                                                                                   \
    .name = nm, .type = t, .count_mode = CR_COUNT_ONE, .scale_exp10 = exp, .offset = offsetof(st, m), \
    .member_size = CR_MEMBER_SIZE(st, m)                                                              \
  }
/* A member m of the elements of array member `array` of st (the fields of a group): the
 * offset is within one element. */
#define CR_ELEMENT_FIELD(st, array, m, nm, t, exp)                                                                      \
  {                                                                                                                     \
    .name = nm, .type = t, .count_mode = CR_COUNT_ONE, .scale_exp10 = exp,                                              \
    .offset = (uint16_t)(offsetof(st, array[0].m) - offsetof(st, array)), .member_size = CR_MEMBER_SIZE(st, array[0].m) \
  }
#define CR_FIELD_RANGE(st, m, nm, t, exp, lo, hi)                                                                     \
  {                                                                                                                   \
    .name = nm, .type = t, .count_mode = CR_COUNT_ONE, .has_range = 1, .scale_exp10 = exp, .offset = offsetof(st, m), \
    .member_size = CR_MEMBER_SIZE(st, m), .raw_min = lo, .raw_max = hi                                                \
  }
#define CR_FIELD_F32_RANGE(st, m, nm, lo, hi)                                                            \
  {                                                                                                      \
    .name = nm, .type = CR_T_F32, .count_mode = CR_COUNT_ONE, .has_range = 1, .offset = offsetof(st, m), \
    .member_size = CR_MEMBER_SIZE(st, m), .f_min = lo, .f_max = hi                                       \
  }
#define CR_ARRAY_COUNTED(st, m, nm, t, exp, count_member)                                                         \
  {                                                                                                               \
    .name = nm, .type = t, .count_mode = CR_COUNT_FIELD, .scale_exp10 = exp, .offset = offsetof(st, m),           \
    .member_size = CR_ELEMENT_SIZE(st, m), .max_count = CR_ARRAY_LENGTH(st, m), .stride = CR_ELEMENT_SIZE(st, m), \
    .count_offset = offsetof(st, count_member)                                                                    \
  }
#define CR_ARRAY_REST(st, m, nm, t, exp, length_member)                                                           \
  {                                                                                                               \
    .name = nm, .type = t, .count_mode = CR_COUNT_REST, .scale_exp10 = exp, .offset = offsetof(st, m),            \
    .member_size = CR_ELEMENT_SIZE(st, m), .max_count = CR_ARRAY_LENGTH(st, m), .stride = CR_ELEMENT_SIZE(st, m), \
    .count_offset = offsetof(st, length_member)                                                                   \
  }
#define CR_GROUP_COUNTED(st, m, nm, count_member, fields_, n)                                                     \
  {                                                                                                               \
    .name = nm, .type = CR_T_GROUP, .count_mode = CR_COUNT_FIELD, .offset = offsetof(st, m),                      \
    .member_size = CR_ELEMENT_SIZE(st, m), .max_count = CR_ARRAY_LENGTH(st, m), .stride = CR_ELEMENT_SIZE(st, m), \
    .count_offset = offsetof(st, count_member), .group = fields_, .group_count = n                                \
  }
/* A group filling the rest of the payload (depth camera points); length_member is a u16. */
#define CR_GROUP_REST(st, m, nm, length_member, fields_, n)                                                       \
  {                                                                                                               \
    .name = nm, .type = CR_T_GROUP, .count_mode = CR_COUNT_REST, .offset = offsetof(st, m),                       \
    .member_size = CR_ELEMENT_SIZE(st, m), .max_count = CR_ARRAY_LENGTH(st, m), .stride = CR_ELEMENT_SIZE(st, m), \
    .count_offset = offsetof(st, length_member), .group = fields_, .group_count = n                               \
  }
#define CR_LAYOUT(nm, fields_) \
  { nm, fields_, (uint8_t)(sizeof(fields_) / sizeof(fields_[0])) }

#ifdef __cplusplus
}
#endif
#endif
