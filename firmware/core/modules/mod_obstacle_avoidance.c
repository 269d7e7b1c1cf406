#include "mod_obstacle_avoidance.h"

#include "../cr_math.h"
#include "../cr_robot.h"

static const cr_obstacle_avoidance_settings defaults = {250u, 600u};
static const cr_general_settings default_general = {1, 1, 0, 10};

/* Sensors within this angle of straight ahead watch the path (ring convention of
 * cr_hal.h: sensor i of n at 360*i/n degrees). */
#define FRONT_HALF_ANGLE_DEG 60u
/* In the slow zone the robot keeps at least this share of its speed, so it reaches
 * the stop distance instead of creeping towards it forever. */
#define SLOW_ZONE_MIN_FRACTION 0.2f

static int faces_front(uint8_t index, uint8_t count) {
  uint16_t bearing = (uint16_t)(360u * index / count);
  return bearing <= FRONT_HALF_ANGLE_DEG || bearing >= 360u - FRONT_HALF_ANGLE_DEG;
}

static void consider(float *nearest, float range_m) {
  if (range_m > 0.0f && (*nearest < 0.0f || range_m < *nearest)) *nearest = range_m;
}

static void acquire(cr_robot *robot) {
  cr_obstacle_avoidance *oa = &robot->obstacle_avoidance;
  float nearest = -1.0f;
  uint8_t i;
  if (robot->general[CR_MOD_ULTRASONIC].enable && cr_robot_module_fitted(robot, CR_MOD_ULTRASONIC)) {
    const cr_ultrasonic *us = &robot->ultrasonic;
    for (i = 0; i < us->settings.sensor_count; ++i)
      if (faces_front(i, us->settings.sensor_count))
        consider(&nearest, (float)us->echo_us[i] * 1e-6f * CR_SPEED_OF_SOUND_M_S * 0.5f);
  }
  if (robot->general[CR_MOD_INFRARED].enable && cr_robot_module_fitted(robot, CR_MOD_INFRARED)) {
    const cr_infrared *ir = &robot->infrared;
    for (i = 0; i < ir->settings.sensor_count; ++i)
      if (faces_front(i, ir->settings.sensor_count)) consider(&nearest, (float)ir->range_mm[i] * 1e-3f);
  }
  oa->nearest_m = nearest;
  if (nearest < 0.0f || nearest >= (float)oa->settings.slow_distance_mm * 1e-3f)
    oa->action = CR_AVOID_CLEAR;
  else if (nearest < (float)oa->settings.stop_distance_mm * 1e-3f)
    oa->action = CR_AVOID_STOP;
  else
    oa->action = CR_AVOID_SLOW;
}

float cr_obstacle_avoidance_limit(cr_robot *robot, float v) {
  cr_obstacle_avoidance *oa = &robot->obstacle_avoidance;
  float stop = (float)oa->settings.stop_distance_mm * 1e-3f;
  float slow = (float)oa->settings.slow_distance_mm * 1e-3f;
  if (!robot->general[CR_MOD_OBSTACLE_AVOIDANCE].enable || v <= 0.0f) return v;
  if (oa->action == CR_AVOID_STOP) return 0.0f;
  if (oa->action == CR_AVOID_SLOW && slow > stop)
    return v * cr_clampf((oa->nearest_m - stop) / (slow - stop), SLOW_ZONE_MIN_FRACTION, 1.0f);
  return v;
}

static void refresh_data(cr_robot *robot) {
  cr_obstacle_avoidance *oa = &robot->obstacle_avoidance;
  oa->data.nearest_mm = oa->nearest_m < 0.0f ? 65535u : cr_round_u16(oa->nearest_m * 1e3f);
  oa->data.action = oa->action;
}

static int check_settings(const cr_robot *robot, const void *settings) {
  const cr_obstacle_avoidance_settings *s = (const cr_obstacle_avoidance_settings *)settings;
  (void)robot;
  return s->stop_distance_mm <= s->slow_distance_mm;
}

static void settings_changed(cr_robot *robot) {
  robot->obstacle_avoidance.nearest_m = -1.0f;
  robot->obstacle_avoidance.action = CR_AVOID_CLEAR;
}

const cr_module_info cr_module_obstacle_avoidance = {
    CR_MODULE_COMMON(CR_MOD_OBSTACLE_AVOIDANCE, obstacle_avoidance),
    .acquire = acquire,
    .refresh_data = refresh_data,
    .check_settings = check_settings,
    .settings_changed = settings_changed,
};
