#include "mod_bumpers.h"

#include "../cr_robot.h"

CR_FITTED_WITH(bumpers)

static const cr_bumpers_settings defaults = {2u, 1u}; /* front and rear */
static const cr_general_settings default_general = {1, 1, 0, 10};

static void acquire(cr_robot *robot) {
  cr_bumpers *b = &robot->bumpers;
  uint8_t pressed = 0;
  uint8_t mask = (uint8_t)((1u << b->settings.sensor_count) - 1u);
  uint8_t new_contacts;
  if (!cr_robot_poll_result(robot, CR_MOD_BUMPERS, robot->hal.bumpers(robot->hal.user, &pressed), 0)) return;
  pressed &= mask;
  new_contacts = (uint8_t)(pressed & (uint8_t)~b->pressed);
  b->pressed = pressed;
  if (new_contacts) {
    cr_robot_report_error(robot, CR_MOD_BUMPERS, CR_ERR_BUMPER_CONTACT, pressed);
    if (b->settings.stop_on_contact) {
      /* The operator may drive away with a new command; navigation waits. */
      cr_robot_cancel_velocity(robot);
      b->holding = 1;
    }
  }
  if (!pressed) b->holding = 0;
}

static void refresh_data(cr_robot *robot) {
  robot->bumpers.data.count = robot->bumpers.settings.sensor_count;
  robot->bumpers.data.pressed = robot->bumpers.pressed;
}

const cr_module_info cr_module_bumpers = {
    CR_MODULE_COMMON(CR_MOD_BUMPERS, bumpers),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
};
