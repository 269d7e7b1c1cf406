/* Battery monitor: voltage, current and a coulomb-counted state of charge. */
#ifndef MOD_BATTERY_H
#define MOD_BATTERY_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_battery_settings {
  uint16_t low_voltage_mv;
  uint16_t capacity_mah;
} cr_battery_settings;

typedef struct cr_battery_data {
  uint16_t voltage_mv;
  int16_t current_ma;
  uint8_t charge_percent;
} cr_battery_data;

typedef struct cr_battery {
  cr_battery_settings settings;
  cr_battery_data data;
  cr_battery_sample sample;
  float charge_percent;
  uint32_t last_sample_ms;
  uint8_t has_sample;
  uint8_t low_reported;
} cr_battery;

extern const cr_module_info cr_module_battery;

#ifdef __cplusplus
}
#endif
#endif
