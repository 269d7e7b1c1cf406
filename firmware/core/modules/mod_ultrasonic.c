#include "mod_ultrasonic.h"

#include <string.h>

#include "../cr_robot.h"

CR_FITTED_WITH(ultrasonic_echo)

/* Eight sensors in a ring; 30 ms is an echo from about 5 m. */
static const cr_ultrasonic_settings defaults = {8u, 30000u};
static const cr_general_settings default_general = {1, 2, 1, 10};

static void acquire(cr_robot *robot) {
  cr_ultrasonic *us = &robot->ultrasonic;
  uint8_t index = us->next_sensor;
  uint16_t echo = 0;
  if (us->settings.sensor_count == 0) return;
  if (index >= us->settings.sensor_count) index = 0;
  if (cr_robot_poll_result(robot, CR_MOD_ULTRASONIC,
                           robot->hal.ultrasonic_echo(robot->hal.user, index, us->settings.max_echo_us, &echo), index))
    us->echo_us[index] = echo > us->settings.max_echo_us ? 0 : echo;
  us->next_sensor = (uint8_t)((index + 1u) % us->settings.sensor_count);
}

static void refresh_data(cr_robot *robot) {
  cr_ultrasonic *us = &robot->ultrasonic;
  us->data.count = us->settings.sensor_count;
  memcpy(us->data.echo_us, us->echo_us, sizeof us->echo_us);
}

static void settings_changed(cr_robot *robot) {
  cr_ultrasonic *us = &robot->ultrasonic;
  memset(us->echo_us, 0, sizeof us->echo_us);
  us->next_sensor = 0;
}

const cr_module_info cr_module_ultrasonic = {
    CR_MODULE_COMMON(CR_MOD_ULTRASONIC, ultrasonic),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
    .settings_changed = settings_changed,
};
