/* Small numeric helpers shared by the modules (single precision: MCU-friendly). */
#ifndef CR_MATH_H
#define CR_MATH_H

#include <stdint.h>

#define CR_PI 3.14159265358979f

/* Normalises an angle to (-pi, pi]. */
float cr_wrap_angle(float a);
float cr_clampf(float v, float lo, float hi);
/* round(v) saturated to the integer type, for scaling to wire units. */
int32_t cr_round_i32(float v);
int16_t cr_round_i16(float v);
uint16_t cr_round_u16(float v);
uint8_t cr_round_u8(float v);
int8_t cr_round_i8(float v);

#endif
