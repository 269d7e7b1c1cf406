/* Ultrasonic ring: fires one sensor per scan, one after another, to avoid crosstalk. */
#ifndef MOD_ULTRASONIC_H
#define MOD_ULTRASONIC_H

#include "../cr_config.h"
#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_ultrasonic_settings {
  uint8_t sensor_count;
  uint16_t max_echo_us;
} cr_ultrasonic_settings;

typedef struct cr_ultrasonic_data {
  uint8_t count;
  uint16_t echo_us[CR_MAX_RANGE_SENSORS];
} cr_ultrasonic_data;

typedef struct cr_ultrasonic {
  cr_ultrasonic_settings settings;
  cr_ultrasonic_data data;
  uint16_t echo_us[CR_MAX_RANGE_SENSORS]; /* latest echo of each sensor */
  uint8_t next_sensor;
} cr_ultrasonic;

extern const cr_module_info cr_module_ultrasonic;

#ifdef __cplusplus
}
#endif
#endif
