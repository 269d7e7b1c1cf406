#include "mod_infrared.h"

#include <string.h>

#include "../cr_robot.h"

CR_FITTED_WITH(infrared_range)

/* Four Sharp-style sensors of 1.5 m reach. */
static const cr_infrared_settings defaults = {4u, 1500u};
static const cr_general_settings default_general = {1, 2, 1, 10};

static void acquire(cr_robot *robot) {
  cr_infrared *ir = &robot->infrared;
  uint8_t i;
  for (i = 0; i < ir->settings.sensor_count; ++i) {
    uint16_t range = 0;
    if (!cr_robot_poll_result(robot, CR_MOD_INFRARED, robot->hal.infrared_range(robot->hal.user, i, &range), i)) continue;
    ir->range_mm[i] = range > ir->settings.max_range_mm ? 0 : range;
  }
}

static void refresh_data(cr_robot *robot) {
  cr_infrared *ir = &robot->infrared;
  ir->data.count = ir->settings.sensor_count;
  memcpy(ir->data.range_mm, ir->range_mm, sizeof ir->range_mm);
}

static void settings_changed(cr_robot *robot) { memset(robot->infrared.range_mm, 0, sizeof robot->infrared.range_mm); }

const cr_module_info cr_module_infrared = {
    CR_MODULE_COMMON(CR_MOD_INFRARED, infrared), .fitted = fitted, .acquire = acquire, .refresh_data = refresh_data,
    .settings_changed = settings_changed,
};
