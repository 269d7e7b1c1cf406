#include "sensor_set.h"

#include <stdio.h>
#include <string.h>

/* Every sensor once: its bit, its --sensors name and the HAL hook that fits it. */
#define SIM_SENSOR_LIST(X)                                \
  X(SIM_SENSOR_LASER, "laser", laser_scan)                \
  X(SIM_SENSOR_ULTRASONIC, "ultrasonic", ultrasonic_echo) \
  X(SIM_SENSOR_INFRARED, "infrared", infrared_range)      \
  X(SIM_SENSOR_BUMPERS, "bumpers", bumpers)               \
  X(SIM_SENSOR_COMPASS, "compass", compass)               \
  X(SIM_SENSOR_IMU, "imu", imu)                           \
  X(SIM_SENSOR_GPS, "gps", gps)                           \
  X(SIM_SENSOR_BATTERY, "battery", battery)               \
  X(SIM_SENSOR_DEPTH, "depth", depth_cloud)               \
  X(SIM_SENSOR_LANDMARKS, "landmarks", landmarks)         \
  X(SIM_SENSOR_VISION, "vision", vision_heading)

#define SENSOR_ROW(bit, name, hook) {name, bit},
static const struct {
  const char *name;
  unsigned bit;
} sensor_table[] = {SIM_SENSOR_LIST(SENSOR_ROW)};
#undef SENSOR_ROW

#define SENSOR_NAME(bit, name, hook) ", " name
static const char sensor_names[] = SIM_SENSOR_LIST(SENSOR_NAME);
#undef SENSOR_NAME

const char *sim_sensor_names(void) { return sensor_names + 2; /* without the first ", " */ }

int sim_sensor_set_parse(const char *list, unsigned *mask, char *error, size_t error_size) {
  unsigned set = 0;
  const char *p = list;
  if (!list || !*list) {
    snprintf(error, error_size, "--sensors needs a comma-separated list of: %s", sim_sensor_names());
    return -1;
  }
  for (;;) {
    const char *end = strchr(p, ',');
    size_t length = end ? (size_t)(end - p) : strlen(p);
    size_t i;
    unsigned bit = 0;
    for (i = 0; i < sizeof sensor_table / sizeof sensor_table[0]; ++i)
      if (strlen(sensor_table[i].name) == length && strncmp(sensor_table[i].name, p, length) == 0) bit = sensor_table[i].bit;
    if (length == 0) {
      snprintf(error, error_size, "--sensors has an empty entry in \"%s\"", list);
      return -1;
    }
    if (!bit) {
      snprintf(error, error_size, "--sensors: unknown sensor \"%.*s\" (known: %s)", (int)length, p, sim_sensor_names());
      return -1;
    }
    if (set & bit) {
      snprintf(error, error_size, "--sensors names \"%.*s\" twice", (int)length, p);
      return -1;
    }
    set |= bit;
    if (!end) break;
    p = end + 1;
  }
  *mask = set;
  return 0;
}

void sim_sensor_set_apply(cr_hal *hal, unsigned mask) {
#define CLEAR_HOOK(bit, name, hook) \
  if (!(mask & (bit))) hal->hook = NULL;
  SIM_SENSOR_LIST(CLEAR_HOOK)
#undef CLEAR_HOOK
}
