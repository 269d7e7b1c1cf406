/* Infrared range sensors, read together each scan. */
#ifndef MOD_INFRARED_H
#define MOD_INFRARED_H

#include "../cr_config.h"
#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_infrared_settings {
  uint8_t sensor_count;
  uint16_t max_range_mm;
} cr_infrared_settings;

typedef struct cr_infrared_data {
  uint8_t count;
  uint16_t range_mm[CR_MAX_RANGE_SENSORS];
} cr_infrared_data;

typedef struct cr_infrared {
  cr_infrared_settings settings;
  cr_infrared_data data;
  uint16_t range_mm[CR_MAX_RANGE_SENSORS];
} cr_infrared;

extern const cr_module_info cr_module_infrared;

#ifdef __cplusplus
}
#endif
#endif
