#include "mod_dead_reckoning.h"

#include <math.h>

#include "../cr_math.h"
#include "../cr_robot.h"

CR_FITTED_WITH(encoders)

/* A small indoor robot: 10 cm wheels, 35 cm base, 30:1 gear, 500-pulse encoders. */
static const cr_dead_reckoning_settings defaults = {0.1f, 30.0f, 500u, 0.35f, 1.0f, 1.0f, 1.0f};
static const cr_general_settings default_general = {1, 1, 1, 5}; /* odometry at 10 Hz with a 20 ms tick */

float cr_dead_reckoning_metres_per_count(const cr_dead_reckoning_settings *s) {
  return CR_PI * s->wheel_diameter_m / (s->gear_ratio * (float)s->pulses_per_rev);
}

void cr_dead_reckoning_add_counts(cr_robot *robot, int32_t left, int32_t right) {
  cr_dead_reckoning *dr = &robot->dead_reckoning;
  dr->left_total += left;
  dr->right_total += right;
  dr->left_pending += left;
  dr->right_pending += right;
  dr->ticks_pending++;
}

void cr_dead_reckoning_update(cr_robot *robot) {
  cr_dead_reckoning *dr = &robot->dead_reckoning;
  const cr_dead_reckoning_settings *s = &dr->settings;
  float c_m = cr_dead_reckoning_metres_per_count(s);
  float du_left = s->umb_cl * c_m * (float)dr->left_pending;
  float du_right = s->umb_cr * c_m * (float)dr->right_pending;
  float ds = 0.5f * (du_right + du_left);
  float dtheta = (du_right - du_left) / (s->umb_eb * s->wheel_base_m);
  float heading = dr->theta + 0.5f * dtheta;
  float dt = cr_robot_tick_seconds(robot) * (float)dr->ticks_pending;

  dr->x += ds * cosf(heading);
  dr->y += ds * sinf(heading);
  dr->theta = cr_wrap_angle(dr->theta + dtheta);
  if (dt > 0.0f) {
    dr->v = ds / dt;
    dr->w = dtheta / dt;
  }
  dr->left_pending = 0;
  dr->right_pending = 0;
  dr->ticks_pending = 0;
}

static void refresh_data(cr_robot *robot) {
  cr_dead_reckoning *dr = &robot->dead_reckoning;
  cr_dead_reckoning_data *d = &dr->data;
  d->time_ms = robot->hal.now_ms(robot->hal.user);
  d->x_tenth_mm = cr_round_i32(dr->x * 1e4f);
  d->y_tenth_mm = cr_round_i32(dr->y * 1e4f);
  d->theta_tenth_mrad = cr_round_i16(dr->theta * 1e4f);
  d->v_mm_s = cr_round_i16(dr->v * 1e3f);
  d->w_mrad_s = cr_round_i16(dr->w * 1e3f);
  d->left_ticks = dr->left_total;
  d->right_ticks = dr->right_total;
}

const cr_module_info cr_module_dead_reckoning = {
    CR_MODULE_COMMON(CR_MOD_DEAD_RECKONING, dead_reckoning),
    .fitted = fitted,
    .refresh_data = refresh_data,
};
