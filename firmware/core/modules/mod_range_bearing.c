#include "mod_range_bearing.h"

#include <string.h>

#include "../cr_robot.h"

CR_FITTED_WITH(landmarks)

/* An RFID reader of 8 m reach all round, as the simulator's landmark sensor. */
static const cr_range_bearing_settings defaults = {8000u, 36000u};
static const cr_general_settings default_general = {1, 10, 1, 10}; /* 5 Hz with a 20 ms tick, each scan reported */

static void acquire(cr_robot *robot) {
  cr_range_bearing *rb = &robot->range_bearing;
  cr_landmark_request request;
  uint8_t count = 0;
  request.max_range_mm = rb->settings.max_range_mm;
  request.fov_cdeg = rb->settings.fov_cdeg;
  request.capacity = (uint8_t)CR_MAX_LANDMARKS;
  if (!cr_robot_poll_result(robot, CR_MOD_RANGE_BEARING, robot->hal.landmarks(robot->hal.user, &request, rb->seen, &count), 0))
    return;
  rb->seen_count = count > CR_MAX_LANDMARKS ? (uint8_t)CR_MAX_LANDMARKS : count;
  rb->seen_time_ms = robot->hal.now_ms(robot->hal.user);
  rb->fresh = 1;
  rb->sightings_total += rb->seen_count;
  /* The periodic report goes out in this tick's output phase, whatever the phase of its
   * countdown (a settings update restarts the two countdowns a phase apart): the
   * coordinator stamps sightings on arrival, so a scan must not wait for its report. */
  robot->runtime[CR_MOD_RANGE_BEARING].report_countdown = 1;
}

/* Hands out the latest acquisition once; a report without one is empty. */
static void refresh_data(cr_robot *robot) {
  cr_range_bearing *rb = &robot->range_bearing;
  uint8_t i, n = rb->fresh ? rb->seen_count : 0;
  rb->data.time_ms = rb->seen_time_ms;
  rb->data.count = n;
  for (i = 0; i < n; ++i) {
    rb->data.barcode[i] = rb->seen[i].barcode;
    rb->data.subject[i] = rb->seen[i].subject;
    rb->data.range_mm[i] = rb->seen[i].range_mm;
    rb->data.bearing_mrad[i] = rb->seen[i].bearing_mrad;
  }
  rb->fresh = 0;
}

static void settings_changed(cr_robot *robot) {
  robot->range_bearing.seen_count = 0;
  robot->range_bearing.fresh = 0;
}

const cr_module_info cr_module_range_bearing = {
    CR_MODULE_COMMON(CR_MOD_RANGE_BEARING, range_bearing),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
    .settings_changed = settings_changed,
};
