#include "cr_tracking.h"

#include "cr_math.h"

#include <math.h>

static float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

void cr_tracking_control(const cr_tracking_settings *s, const cr_tracking_input *in, cr_tracking_command *out) {
  /* Heading of the target relative to ours: measured when the marker shows, else estimated. */
  float delta = in->seen && in->seen_heading ? in->seen_heading_difference : cr_wrap_angle(in->target_theta - in->theta);
  float cd = cosf(delta), sd = sinf(delta);
  /* Where the target is in our body frame. */
  float rel_x, rel_y;
  float want_x, want_y, err_x, err_y, speed;
  if (in->seen) {
    rel_x = in->seen_x;
    rel_y = in->seen_y;
  } else {
    float c = cosf(in->theta), sn = sinf(in->theta);
    float dx = in->target_x - in->x, dy = in->target_y - in->y;
    rel_x = c * dx + sn * dy;
    rel_y = -sn * dx + c * dy;
  }
  /* We want to be at target ⊕ offset, i.e. the target at −R(delta)·offset from us. */
  want_x = -(cd * s->offset_forward - sd * s->offset_left);
  want_y = -(sd * s->offset_forward + cd * s->offset_left);
  err_x = rel_x - want_x;
  err_y = rel_y - want_y;
  /* Proportional on the error plus the target's own velocity, fed forward. */
  out->forward = s->k_position * err_x + in->target_v * cd;
  out->lateral = s->k_position * err_y + in->target_v * sd;
  speed = sqrtf(out->forward * out->forward + out->lateral * out->lateral);
  if (speed > s->max_speed && speed > 0.0f) {
    out->forward *= s->max_speed / speed;
    out->lateral *= s->max_speed / speed;
  }
  out->yaw_rate = clampf(s->k_yaw * delta + in->target_w, -s->max_yaw_rate, s->max_yaw_rate);
  out->climb = clampf(s->k_altitude * (s->altitude - in->altitude), -s->max_climb, s->max_climb);
}

const cr_tracking_settings *cr_tracking_defaults(void) {
  static const cr_tracking_settings defaults = {0.0f, 0.0f, 3.0f, 1.2f, 1.0f, 1.5f, 2.0f, 0.8f, 1.2f};
  return &defaults;
}
