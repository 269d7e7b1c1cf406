/* Laser scanner: one scan per acquisition, reported as fragments (docs/protocol.md). */
#ifndef MOD_LASER_H
#define MOD_LASER_H

#include "../cr_config.h"
#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CR_LASER_FRAGMENT_HEADER 13u
#define CR_LASER_RANGES_PER_FRAGMENT 120u /* (253 - 13) / 2 */

typedef struct cr_laser_settings {
  uint16_t fov_cdeg;
  uint8_t resolution_cdeg;
  uint16_t max_range_mm;
} cr_laser_settings;

/* One fragment, the payload of a LaserData report. */
typedef struct cr_laser_data {
  uint32_t time_ms; /* robot clock at acquisition */
  uint16_t scan_id;
  uint8_t fragment;
  uint8_t fragment_count;
  uint16_t first_index;
  int16_t angle_min_cdeg;
  uint8_t angle_step_cdeg;
  uint16_t range_count; /* not on the wire: the ranges fill the rest of the payload */
  uint16_t range_mm[CR_LASER_RANGES_PER_FRAGMENT];
} cr_laser_data;

typedef struct cr_laser {
  cr_laser_settings settings;
  cr_laser_data data;
  uint16_t ranges_mm[CR_LASER_MAX_RANGES];
  cr_laser_request scan; /* geometry of the scan in ranges_mm */
  uint16_t scan_id;
  uint32_t scan_time_ms; /* when ranges_mm was taken */
  uint8_t has_scan;
} cr_laser;

extern const cr_module_info cr_module_laser;

/* Ranges of a scan with these settings: fov / resolution + 1. */
uint16_t cr_laser_range_count(const cr_laser_settings *s);

#ifdef __cplusplus
}
#endif
#endif
