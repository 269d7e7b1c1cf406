/* Vision heading: an absolute heading from a camera with its own frame rate (stereo
 * odometry against the mapped scene, a visual compass; SPEC §8's delayed measurement).
 * The result comes late, so the report carries the robot clock of the frame's
 * acquisition (`time`, the clock of the dead-reckoning and IMU reports) and its age when
 * sent; the heading is the robot's, clockwise from north in 0.01 degrees like the compass
 * report. A report goes out for each new frame, in the tick it arrives (report_due): none
 * for a frame the camera dropped, none for one older than max_age on arrival. */
#ifndef MOD_VISION_HEADING_H
#define MOD_VISION_HEADING_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_vision_heading_settings {
  uint16_t max_age_ms; /* frames older than this on arrival are not reported; 0 = any age */
} cr_vision_heading_settings;

typedef struct cr_vision_heading_data {
  uint32_t time_ms;      /* robot clock when the frame was taken (0 before the first frame) */
  uint16_t heading_cdeg; /* clockwise from north, 0..35999, as the compass */
  uint16_t latency_ms;   /* robot clock from the frame's acquisition to this report */
} cr_vision_heading_data;

typedef struct cr_vision_heading {
  cr_vision_heading_settings settings;
  cr_vision_heading_data data;
  cr_vision_heading_sample frame; /* the latest frame reported or to report */
  uint8_t has_frame;
  uint8_t fresh;         /* a frame not reported yet */
  uint32_t frames_total; /* frames the HAL delivered, for the tests and the host's statistics */
  uint32_t frames_stale; /* of those, not reported for max_age */
} cr_vision_heading;

extern const cr_module_info cr_module_vision_heading;

#ifdef __cplusplus
}
#endif
#endif
