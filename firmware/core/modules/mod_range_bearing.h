/* Range-bearing landmark sensor (an RFID reader or a barcode camera, SPEC §10): the
 * landmarks in view with their signature, range and bearing. With auto_report on, each
 * scan is reported in the tick it is taken, stamped with the robot clock of its acquisition,
 * and only once: a report without a scan since the last one (report_interval shorter than
 * scan_interval, or GetModuleData) carries count 0, so no sighting is fused twice. The data fields are those of the
 * range_bearing module of resources/protocol/mrclam-robot.json (barcode, subject, range,
 * bearing), as counted arrays, so one decoder serves the dataset and the robots. */
#ifndef MOD_RANGE_BEARING_H
#define MOD_RANGE_BEARING_H

#include "../cr_config.h"
#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_range_bearing_settings {
  uint16_t max_range_mm;
  uint16_t fov_cdeg;
} cr_range_bearing_settings;

typedef struct cr_range_bearing_data {
  uint32_t time_ms; /* robot clock at the scan reported (0 with count 0 and no scan yet) */
  uint8_t count;
  uint16_t barcode[CR_MAX_LANDMARKS];
  uint16_t subject[CR_MAX_LANDMARKS];
  uint16_t range_mm[CR_MAX_LANDMARKS];
  int16_t bearing_mrad[CR_MAX_LANDMARKS];
} cr_range_bearing_data;

typedef struct cr_range_bearing {
  cr_range_bearing_settings settings;
  cr_range_bearing_data data;
  cr_landmark_sighting seen[CR_MAX_LANDMARKS];
  uint8_t seen_count;
  uint32_t seen_time_ms;    /* when seen was taken */
  uint8_t fresh;            /* an acquisition not reported yet */
  uint32_t sightings_total; /* for the tests and the host's statistics */
} cr_range_bearing;

extern const cr_module_info cr_module_range_bearing;

#ifdef __cplusplus
}
#endif
#endif
