#include "mod_velocity_pid.h"

#include <math.h>

#include "../cr_math.h"
#include "../cr_robot.h"

/* Gains in duty percent per m/s of speed error, tuned on the host physics
 * (1 m/s at full duty, 0.1 s motor time constant). */
static const cr_velocity_pid_settings defaults = {120.0f, 600.0f, 0.0f, 120.0f, 600.0f, 0.0f, 1000u};
static const cr_general_settings default_general = {1, 1, 0, 10};

void cr_velocity_pid_set_body_velocity(cr_robot *robot, float v, float w) {
  cr_velocity_pid *pid = &robot->velocity_pid;
  const cr_dead_reckoning_settings *geometry = &robot->dead_reckoning.settings;
  float half_base = 0.5f * geometry->wheel_base_m * geometry->umb_eb;
  float right = v + w * half_base;
  float left = v - w * half_base;
  float limit = (float)pid->settings.max_wheel_speed_mm_s * 1e-3f;
  float largest = fabsf(left) > fabsf(right) ? fabsf(left) : fabsf(right);
  if (largest > limit) {
    left *= limit / largest;
    right *= limit / largest;
  }
  pid->left.target = left;
  pid->right.target = right;
}

void cr_velocity_pid_add_counts(cr_robot *robot, int32_t left, int32_t right) {
  cr_velocity_pid *pid = &robot->velocity_pid;
  pid->left_pending += left;
  pid->right_pending += right;
  pid->ticks_pending++;
}

/* Integration stops while the output saturates, so the integral cannot wind up. */
static float run_controller(cr_wheel_controller *c, float kp, float ki, float kd, float dt, float limit) {
  float error = c->target - c->measured;
  float derivative = dt > 0.0f ? (error - c->previous_error) / dt : 0.0f;
  float candidate = c->integral + error * dt;
  float output = kp * error + ki * candidate + kd * derivative;
  if (output > limit || output < -limit)
    output = cr_clampf(output, -limit, limit);
  else
    c->integral = candidate;
  c->previous_error = error;
  if (c->target == 0.0f && fabsf(c->measured) < 1e-3f) {
    /* Standing still: forget the integral so the motors do not creep. */
    c->integral = 0.0f;
    output = 0.0f;
  }
  return output;
}

void cr_velocity_pid_update(cr_robot *robot) {
  cr_velocity_pid *pid = &robot->velocity_pid;
  const cr_velocity_pid_settings *s = &pid->settings;
  const cr_dead_reckoning_settings *geometry = &robot->dead_reckoning.settings;
  float dt = cr_robot_tick_seconds(robot) * (float)pid->ticks_pending;
  float c_m = cr_dead_reckoning_metres_per_count(geometry);
  float limit = (float)robot->motor_driver.settings.max_duty_percent;
  float left_duty, right_duty;

  if (dt > 0.0f) {
    pid->left.measured = geometry->umb_cl * c_m * (float)pid->left_pending / dt;
    pid->right.measured = geometry->umb_cr * c_m * (float)pid->right_pending / dt;
  }
  pid->left_pending = 0;
  pid->right_pending = 0;
  pid->ticks_pending = 0;

  if (robot->general[CR_MOD_VELOCITY_PID].enable) {
    left_duty = run_controller(&pid->left, s->kp_left, s->ki_left, s->kd_left, dt, limit);
    right_duty = run_controller(&pid->right, s->kp_right, s->ki_right, s->kd_right, dt, limit);
  } else {
    /* Open loop: max_wheel_speed is taken as the speed at full duty. */
    float full = (float)s->max_wheel_speed_mm_s * 1e-3f;
    left_duty = 100.0f * pid->left.target / full;
    right_duty = 100.0f * pid->right.target / full;
  }
  cr_motor_driver_request(robot, left_duty, right_duty);
}

static void refresh_data(cr_robot *robot) {
  cr_velocity_pid *pid = &robot->velocity_pid;
  pid->data.target_left_mm_s = cr_round_i16(pid->left.target * 1e3f);
  pid->data.target_right_mm_s = cr_round_i16(pid->right.target * 1e3f);
  pid->data.measured_left_mm_s = cr_round_i16(pid->left.measured * 1e3f);
  pid->data.measured_right_mm_s = cr_round_i16(pid->right.measured * 1e3f);
}

static void settings_changed(cr_robot *robot) {
  robot->velocity_pid.left.integral = 0.0f;
  robot->velocity_pid.right.integral = 0.0f;
}

static int fitted(const cr_hal *hal) { return hal->motor_output != NULL && hal->encoders != NULL; }

const cr_module_info cr_module_velocity_pid = {
    CR_MODULE_COMMON(CR_MOD_VELOCITY_PID, velocity_pid),
    .fitted = fitted,
    .refresh_data = refresh_data,
    .settings_changed = settings_changed,
};
