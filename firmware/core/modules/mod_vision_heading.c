#include "mod_vision_heading.h"

#include <math.h>

#include "../cr_math.h"
#include "../cr_robot.h"

CR_FITTED_WITH(vision_heading)

/* The console's filter keeps a second of history: an older heading would be refused there. */
static const cr_vision_heading_settings defaults = {1000u};
/* Polled every tick so a frame is reported in the tick it finishes: its delay is the
 * camera's, not the poll's. */
static const cr_general_settings default_general = {1, 1, 1, 1};

static void acquire(cr_robot *robot) {
  cr_vision_heading *v = &robot->vision_heading;
  cr_vision_heading_sample frame;
  uint32_t age;
  frame.fresh = 0;
  if (!cr_robot_poll_result(robot, CR_MOD_VISION_HEADING, robot->hal.vision_heading(robot->hal.user, &frame), 0)) return;
  if (!frame.fresh) return;
  v->frames_total++;
  age = robot->hal.now_ms(robot->hal.user) - frame.taken_ms; /* unsigned: the clock may wrap */
  if (v->settings.max_age_ms != 0 && age > v->settings.max_age_ms) {
    v->frames_stale++;
    return;
  }
  v->frame = frame;
  v->has_frame = 1;
  v->fresh = 1;
}

static int report_due(const cr_robot *robot) { return robot->vision_heading.fresh; }

static void refresh_data(cr_robot *robot) {
  cr_vision_heading *v = &robot->vision_heading;
  float heading;
  uint32_t age;
  if (!v->has_frame) return; /* GetModuleData before the first frame: zeros */
  heading = fmodf(v->frame.heading_deg, 360.0f);
  if (heading < 0.0f) heading += 360.0f;
  age = robot->hal.now_ms(robot->hal.user) - v->frame.taken_ms;
  v->data.time_ms = v->frame.taken_ms;
  v->data.heading_cdeg = cr_round_u16(heading * 100.0f);
  if (v->data.heading_cdeg >= 36000u) v->data.heading_cdeg = 0;
  v->data.latency_ms = (uint16_t)(age > 0xFFFFu ? 0xFFFFu : age);
  v->fresh = 0;
}

static void settings_changed(cr_robot *robot) { robot->vision_heading.fresh = 0; }

const cr_module_info cr_module_vision_heading = {
    CR_MODULE_COMMON(CR_MOD_VISION_HEADING, vision_heading),
    .fitted = fitted,
    .acquire = acquire,
    .report_due = report_due,
    .refresh_data = refresh_data,
    .settings_changed = settings_changed,
};
