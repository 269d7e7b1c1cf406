#include "mod_motor_driver.h"

#include "../cr_math.h"
#include "../cr_robot.h"

CR_FITTED_WITH(motor_output)

/* 0x58 is the MD03's factory address (0xB0 as an 8-bit bus address); 10 A limit. */
static const cr_motor_driver_settings defaults = {0x58u, 0u, 100u, 100u};
static const cr_general_settings default_general = {1, 10, 0, 50};

void cr_motor_driver_request(cr_robot *robot, float left_percent, float right_percent) {
  robot->motor_driver.requested_left = left_percent;
  robot->motor_driver.requested_right = right_percent;
}

void cr_motor_driver_apply(cr_robot *robot) {
  cr_motor_driver *md = &robot->motor_driver;
  cr_motor_output out;
  float limit = (float)md->settings.max_duty_percent;
  if (!robot->general[CR_MOD_MOTOR_DRIVER].enable || !cr_robot_module_fitted(robot, CR_MOD_MOTOR_DRIVER)) {
    /* A disabled driver holds the motors still rather than freezing the last duty. */
    md->requested_left = 0.0f;
    md->requested_right = 0.0f;
  }
  md->applied_left = cr_round_i8(cr_clampf(md->requested_left, -limit, limit));
  md->applied_right = cr_round_i8(cr_clampf(md->requested_right, -limit, limit));
  if (!robot->hal.motor_output) return;
  out.left_duty_percent = md->applied_left;
  out.right_duty_percent = md->applied_right;
  out.acceleration = md->settings.acceleration;
  out.current_limit_dA = md->settings.current_limit_dA;
  out.i2c_address = md->settings.i2c_address;
  cr_robot_poll_result(robot, CR_MOD_MOTOR_DRIVER, robot->hal.motor_output(robot->hal.user, &out), 0);
}

static void acquire(cr_robot *robot) {
  cr_motor_driver *md = &robot->motor_driver;
  if (robot->hal.motor_status)
    cr_robot_poll_result(robot, CR_MOD_MOTOR_DRIVER, robot->hal.motor_status(robot->hal.user, &md->status), 1);
}

static void refresh_data(cr_robot *robot) {
  cr_motor_driver *md = &robot->motor_driver;
  md->data.left_duty_percent = md->applied_left;
  md->data.right_duty_percent = md->applied_right;
  md->data.left_current_dA = md->status.left_current_dA;
  md->data.right_current_dA = md->status.right_current_dA;
  md->data.temperature_c = md->status.temperature_c;
}

const cr_module_info cr_module_motor_driver = {
    CR_MODULE_COMMON(CR_MOD_MOTOR_DRIVER, motor_driver),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
};
