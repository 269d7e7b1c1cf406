/* Electronic compass: heading plus magnetometer, accepted while the field strength
 * stays near its start value (SPEC §8). */
#ifndef MOD_COMPASS_H
#define MOD_COMPASS_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_compass_settings {
  uint8_t field_threshold_percent;
  int16_t declination_cdeg;
} cr_compass_settings;

typedef struct cr_compass_data {
  uint16_t heading_cdeg;
  int16_t mx_tenth_ut, my_tenth_ut, mz_tenth_ut;
  uint16_t field_tenth_ut;
  uint8_t accepted;
} cr_compass_data;

typedef struct cr_compass {
  cr_compass_settings settings;
  cr_compass_data data;
  float heading_deg; /* true heading (declination applied) */
  float field_ut;
  float reference_field_ut; /* field strength of the first sample */
  uint8_t has_reference;
  uint8_t accepted;
  cr_compass_sample sample;
} cr_compass;

extern const cr_module_info cr_module_compass;

#ifdef __cplusplus
}
#endif
#endif
