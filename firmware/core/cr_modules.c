/* The module registry: the descriptors in module-ID order. */
#include "cr_module.h"

#include "cr_robot.h"

#define G cr_general_settings
static const cr_field general_fields[] = {
    CR_FIELD_RANGE(G, enable, "enable", CR_T_U8, 0, 0, 1),
    CR_FIELD_RANGE(G, scan_interval, "scan_interval", CR_T_U8, 0, 1, 255),
    CR_FIELD_RANGE(G, auto_report, "auto_report", CR_T_U8, 0, 0, 1),
    CR_FIELD_RANGE(G, report_interval, "report_interval", CR_T_U8, 0, 1, 255),
};
#undef G
const cr_layout cr_general_settings_layout = CR_LAYOUT("general", general_fields);

static const cr_module_info *const module_table[CR_MODULE_COUNT] = {
    &cr_module_communication,
    &cr_module_dead_reckoning,
    &cr_module_motor_driver,
    &cr_module_velocity_pid,
    &cr_module_ultrasonic,
    &cr_module_compass,
    &cr_module_infrared,
    &cr_module_bumpers,
    &cr_module_imu,
    &cr_module_battery,
    &cr_module_waypoint_navigation,
    &cr_module_obstacle_avoidance,
    &cr_module_gps,
    &cr_module_laser,
    &cr_module_depth_camera,
    &cr_module_range_bearing,
    &cr_module_vision_heading,
};

const cr_module_info *cr_module_find(uint8_t id) {
  if (id < 1 || id > CR_MODULE_COUNT) return NULL;
  return module_table[id - 1];
}
