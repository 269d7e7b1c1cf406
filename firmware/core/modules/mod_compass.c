#include "mod_compass.h"

#include <math.h>

#include "../cr_math.h"
#include "../cr_robot.h"

CR_FITTED_WITH(compass)

static const cr_compass_settings defaults = {20u, 0};
static const cr_general_settings default_general = {1, 5, 1, 50}; /* a heading report every second */

static void acquire(cr_robot *robot) {
  cr_compass *c = &robot->compass;
  cr_compass_sample sample;
  if (!cr_robot_poll_result(robot, CR_MOD_COMPASS, robot->hal.compass(robot->hal.user, &sample), 0)) return;
  c->sample = sample;
  c->heading_deg = fmodf(sample.heading_deg + (float)c->settings.declination_cdeg * 0.01f, 360.0f);
  if (c->heading_deg < 0.0f) c->heading_deg += 360.0f;
  c->field_ut = sqrtf(sample.mx_ut * sample.mx_ut + sample.my_ut * sample.my_ut + sample.mz_ut * sample.mz_ut);
  /* Near iron or motors the field changes; the heading is then not to be trusted. */
  if (!c->has_reference) {
    c->reference_field_ut = c->field_ut;
    c->has_reference = 1;
  }
  c->accepted =
      fabsf(c->field_ut - c->reference_field_ut) <= (float)c->settings.field_threshold_percent * 0.01f * c->reference_field_ut;
}

static void refresh_data(cr_robot *robot) {
  cr_compass *c = &robot->compass;
  c->data.heading_cdeg = cr_round_u16(c->heading_deg * 100.0f);
  if (c->data.heading_cdeg >= 36000u) c->data.heading_cdeg = 0;
  c->data.mx_tenth_ut = cr_round_i16(c->sample.mx_ut * 10.0f);
  c->data.my_tenth_ut = cr_round_i16(c->sample.my_ut * 10.0f);
  c->data.mz_tenth_ut = cr_round_i16(c->sample.mz_ut * 10.0f);
  c->data.field_tenth_ut = cr_round_u16(c->field_ut * 10.0f);
  c->data.accepted = c->accepted;
}

const cr_module_info cr_module_compass = {
    CR_MODULE_COMMON(CR_MOD_COMPASS, compass),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
};
