#include "mod_laser.h"

#include <string.h>

#include "../cr_robot.h"

CR_FITTED_WITH(laser_scan)

/* A SICK-style 180 degree scanner at 0.5 degree: 361 ranges, three fragments. */
static const cr_laser_settings defaults = {18000u, 50u, 20000u};
static const cr_general_settings default_general = {1, 10, 1, 10}; /* 5 Hz with a 20 ms tick */

uint16_t cr_laser_range_count(const cr_laser_settings *s) { return (uint16_t)(s->fov_cdeg / s->resolution_cdeg + 1u); }

static void acquire(cr_robot *robot) {
  cr_laser *l = &robot->laser;
  cr_laser_request request;
  request.count = cr_laser_range_count(&l->settings);
  request.angle_step_cdeg = l->settings.resolution_cdeg;
  request.angle_min_cdeg = (int16_t) - (int16_t)(l->settings.fov_cdeg / 2u);
  request.max_range_mm = l->settings.max_range_mm;
  if (!cr_robot_poll_result(robot, CR_MOD_LASER, robot->hal.laser_scan(robot->hal.user, &request, l->ranges_mm), 0)) return;
  l->scan = request;
  l->scan_time_ms = robot->hal.now_ms(robot->hal.user);
  l->scan_id++;
  l->has_scan = 1;
}

/* Every fragment repeats the scan geometry so the console can place it alone. */
static void send_data(cr_robot *robot) {
  cr_laser *l = &robot->laser;
  uint16_t first, per_fragment;
  uint8_t fragment = 0;
  uint8_t fragment_count;
  if (!l->has_scan && robot->hal.laser_scan) acquire(robot);
  if (!l->has_scan) return;
  /* As few fragments as fit, the ranges shared evenly (361: 91 + 91 + 91 + 88), so no
   * fragment is a stub. */
  fragment_count = (uint8_t)((l->scan.count + CR_LASER_RANGES_PER_FRAGMENT - 1u) / CR_LASER_RANGES_PER_FRAGMENT);
  per_fragment = (uint16_t)((l->scan.count + fragment_count - 1u) / fragment_count);
  for (first = 0; first < l->scan.count; first = (uint16_t)(first + per_fragment)) {
    uint16_t n = (uint16_t)(l->scan.count - first);
    if (n > per_fragment) n = per_fragment;
    l->data.time_ms = l->scan_time_ms;
    l->data.scan_id = l->scan_id;
    l->data.fragment = fragment++;
    l->data.fragment_count = fragment_count;
    l->data.first_index = first;
    l->data.angle_min_cdeg = l->scan.angle_min_cdeg;
    l->data.angle_step_cdeg = l->scan.angle_step_cdeg;
    l->data.range_count = n;
    memcpy(l->data.range_mm, l->ranges_mm + first, (size_t)n * sizeof l->ranges_mm[0]);
    cr_robot_send_layout(robot, (uint8_t)(CR_PT_MODULE_DATA_BASE + CR_MOD_LASER), &cr_laser_data_layout, &l->data);
  }
}

static int check_settings(const cr_robot *robot, const void *settings) {
  (void)robot;
  return cr_laser_range_count((const cr_laser_settings *)settings) <= CR_LASER_MAX_RANGES;
}

static void settings_changed(cr_robot *robot) { robot->laser.has_scan = 0; /* the old scan has the old geometry */ }

const cr_module_info cr_module_laser = {
    CR_MODULE_COMMON(CR_MOD_LASER, laser),
    .fitted = fitted,
    .acquire = acquire,
    .send_data = send_data,
    .check_settings = check_settings,
    .settings_changed = settings_changed,
};
