/* Obstacle avoidance: slows and stops forward motion near obstacles seen by the
 * ultrasonic and infrared sensors facing the front (autonomous mode). */
#ifndef MOD_OBSTACLE_AVOIDANCE_H
#define MOD_OBSTACLE_AVOIDANCE_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_obstacle_avoidance_settings {
  uint16_t stop_distance_mm;
  uint16_t slow_distance_mm;
} cr_obstacle_avoidance_settings;

typedef struct cr_obstacle_avoidance_data {
  uint16_t nearest_mm; /* 65535 = nothing seen */
  uint8_t action;
} cr_obstacle_avoidance_data;

enum cr_avoid_action { CR_AVOID_CLEAR = 0, CR_AVOID_SLOW = 1, CR_AVOID_STOP = 2 };

typedef struct cr_obstacle_avoidance {
  cr_obstacle_avoidance_settings settings;
  cr_obstacle_avoidance_data data;
  float nearest_m; /* negative = nothing seen */
  uint8_t action;
} cr_obstacle_avoidance;

extern const cr_module_info cr_module_obstacle_avoidance;

/* Limits a forward velocity by the nearest obstacle in front. */
float cr_obstacle_avoidance_limit(struct cr_robot *robot, float v);

#ifdef __cplusplus
}
#endif
#endif
