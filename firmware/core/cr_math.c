#include "cr_math.h"

#include <math.h>

float cr_wrap_angle(float a) {
  const float two_pi = 2.0f * CR_PI;
  if (a > CR_PI || a <= -CR_PI) {
    a = fmodf(a + CR_PI, two_pi);
    if (a <= 0.0f) a += two_pi;
    a -= CR_PI;
  }
  return a;
}

float cr_clampf(float v, float lo, float hi) {
  if (v < lo) return lo;
  if (v > hi) return hi;
  return v;
}

/* Saturate before converting: an out-of-range float to int conversion is undefined. */
static float round_clamped(float v, float lo, float hi) {
  if (v != v) return 0.0f;
  v = floorf(v + 0.5f);
  return cr_clampf(v, lo, hi);
}

int32_t cr_round_i32(float v) {
  /* 2147483520 is the largest float below 2^31. */
  return (int32_t)round_clamped(v, -2147483520.0f, 2147483520.0f);
}

int16_t cr_round_i16(float v) { return (int16_t)round_clamped(v, -32768.0f, 32767.0f); }

uint16_t cr_round_u16(float v) { return (uint16_t)round_clamped(v, 0.0f, 65535.0f); }

uint8_t cr_round_u8(float v) { return (uint8_t)round_clamped(v, 0.0f, 255.0f); }

int8_t cr_round_i8(float v) { return (int8_t)round_clamped(v, -128.0f, 127.0f); }
