/* GPS receiver. The origin is stored for the coordinator, which turns latitude and
 * longitude into map coordinates. */
#ifndef MOD_GPS_H
#define MOD_GPS_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_gps_settings {
  int32_t origin_lat_e7;
  int32_t origin_lon_e7;
} cr_gps_settings;

typedef struct cr_gps_data {
  int32_t lat_e7;
  int32_t lon_e7;
  int32_t alt_cm;
  uint8_t fix;
  uint8_t satellites;
} cr_gps_data;

typedef struct cr_gps {
  cr_gps_settings settings;
  cr_gps_data data;
  cr_gps_sample sample;
} cr_gps;

extern const cr_module_info cr_module_gps;

#ifdef __cplusplus
}
#endif
#endif
