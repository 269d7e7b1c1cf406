/* Which simulated sensors a robot carries (cairn-robot --sensors, a scenario's per-robot
 * "sensors"). A sensor left out gets a NULL HAL hook, so its firmware module is absent
 * from the boot-up module_mask and commands to it answer no_such_module, exactly as on a
 * board without that hardware. Motors and encoders are always fitted. */
#ifndef SENSOR_SET_H
#define SENSOR_SET_H

#include <stddef.h>

#include "cr_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

enum sim_sensor {
  SIM_SENSOR_LASER = 1u << 0,
  SIM_SENSOR_ULTRASONIC = 1u << 1,
  SIM_SENSOR_INFRARED = 1u << 2,
  SIM_SENSOR_BUMPERS = 1u << 3,
  SIM_SENSOR_COMPASS = 1u << 4,
  SIM_SENSOR_IMU = 1u << 5,
  SIM_SENSOR_GPS = 1u << 6,
  SIM_SENSOR_BATTERY = 1u << 7,
  SIM_SENSOR_DEPTH = 1u << 8,
  SIM_SENSOR_LANDMARKS = 1u << 9, /* range-bearing landmark sensor; a world robot only */
  SIM_SENSOR_VISION = 1u << 10    /* vision heading (late absolute heading); not in the default set */
};

/* Everything but the depth camera and the vision heading: what a robot carried before
 * sensor sets existed, and the landmark reader (in a world without landmarks it reports
 * nothing in view). */
#define SIM_SENSORS_DEFAULT                                                                                                    \
  (SIM_SENSOR_LASER | SIM_SENSOR_ULTRASONIC | SIM_SENSOR_INFRARED | SIM_SENSOR_BUMPERS | SIM_SENSOR_COMPASS | SIM_SENSOR_IMU | \
   SIM_SENSOR_GPS | SIM_SENSOR_BATTERY | SIM_SENSOR_LANDMARKS)

/* Parses a comma-separated list of names ("laser,depth"). Returns 0 with the set in *mask,
 * or -1 with a one-line reason naming the unknown or repeated entry and the known names. */
int sim_sensor_set_parse(const char *list, unsigned *mask, char *error, size_t error_size);
/* Clears the HAL hooks of the sensors not in mask (call before cr_robot_init). */
void sim_sensor_set_apply(cr_hal *hal, unsigned mask);
/* "laser, ultrasonic, …, landmarks": the names --sensors takes, for messages and --help. */
const char *sim_sensor_names(void);

#ifdef __cplusplus
}
#endif
#endif
