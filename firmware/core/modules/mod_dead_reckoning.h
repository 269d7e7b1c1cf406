/* Dead reckoning: wheel odometry with UMBmark correction (SPEC §7). */
#ifndef MOD_DEAD_RECKONING_H
#define MOD_DEAD_RECKONING_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_dead_reckoning_settings {
  float wheel_diameter_m;
  float gear_ratio;
  uint16_t pulses_per_rev; /* per motor revolution */
  float wheel_base_m;
  float umb_cl, umb_cr, umb_eb;
} cr_dead_reckoning_settings;

typedef struct cr_dead_reckoning_data {
  uint32_t time_ms;
  int32_t x_tenth_mm;
  int32_t y_tenth_mm;
  int16_t theta_tenth_mrad;
  int16_t v_mm_s;
  int16_t w_mrad_s;
  int32_t left_ticks;
  int32_t right_ticks;
} cr_dead_reckoning_data;

typedef struct cr_dead_reckoning {
  cr_dead_reckoning_settings settings;
  cr_dead_reckoning_data data;
  float x, y, theta;                   /* m, m, rad in (-pi, pi] */
  float v, w;                          /* m/s, rad/s over the last update */
  int32_t left_total, right_total;     /* encoder counts since start */
  int32_t left_pending, right_pending; /* counts not yet integrated */
  uint16_t ticks_pending;
} cr_dead_reckoning;

extern const cr_module_info cr_module_dead_reckoning;

/* c_m = pi D / (n C_e): wheel travel per encoder count. */
float cr_dead_reckoning_metres_per_count(const cr_dead_reckoning_settings *s);
/* Adds this tick's encoder counts to the pending totals. */
void cr_dead_reckoning_add_counts(struct cr_robot *robot, int32_t left, int32_t right);
/* Processing phase: integrates the pending counts into the pose. */
void cr_dead_reckoning_update(struct cr_robot *robot);

#ifdef __cplusplus
}
#endif
#endif
