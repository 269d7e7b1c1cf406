/* Velocity PID: one controller per wheel turns target wheel speeds into duty cycles. */
#ifndef MOD_VELOCITY_PID_H
#define MOD_VELOCITY_PID_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_velocity_pid_settings {
  float kp_left, ki_left, kd_left;
  float kp_right, ki_right, kd_right;
  uint16_t max_wheel_speed_mm_s;
} cr_velocity_pid_settings;

typedef struct cr_velocity_pid_data {
  int16_t target_left_mm_s;
  int16_t target_right_mm_s;
  int16_t measured_left_mm_s;
  int16_t measured_right_mm_s;
} cr_velocity_pid_data;

typedef struct cr_wheel_controller {
  float target;   /* m/s */
  float measured; /* m/s */
  float integral;
  float previous_error;
} cr_wheel_controller;

typedef struct cr_velocity_pid {
  cr_velocity_pid_settings settings;
  cr_velocity_pid_data data;
  cr_wheel_controller left, right;
  int32_t left_pending, right_pending; /* encoder counts since the last run */
  uint16_t ticks_pending;
} cr_velocity_pid;

extern const cr_module_info cr_module_velocity_pid;

/* Sets wheel targets for a body velocity: v_R = v + w b/2, v_L = v - w b/2, scaled
 * down together when a wheel would exceed max_wheel_speed (the curvature is kept). */
void cr_velocity_pid_set_body_velocity(struct cr_robot *robot, float v, float w);
void cr_velocity_pid_add_counts(struct cr_robot *robot, int32_t left, int32_t right);
/* Processing phase: runs both controllers and requests duty cycles. */
void cr_velocity_pid_update(struct cr_robot *robot);

#ifdef __cplusplus
}
#endif
#endif
