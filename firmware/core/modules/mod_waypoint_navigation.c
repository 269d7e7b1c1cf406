#include "mod_waypoint_navigation.h"

#include <math.h>

#include "../cr_math.h"
#include "../cr_robot.h"

/* k_alpha > k_rho > 0 keeps the polar controller stable (SPEC §9). */
static const cr_waypoint_navigation_settings defaults = {0.8f, 2.0f, 1.5f, 50u, 50u, 300u, 1000u};
static const cr_general_settings default_general = {1, 1, 1, 25};

uint8_t cr_navigation_set_waypoints(cr_robot *robot, uint8_t append, const cr_waypoint *points, uint8_t n) {
  cr_waypoint_navigation *nav = &robot->waypoint_navigation;
  uint8_t start = append ? nav->count : 0;
  uint8_t i;
  if (append > 1) return CR_ACK_OUT_OF_RANGE;
  if ((uint16_t)start + n > CR_MAX_WAYPOINTS) return CR_ACK_OUT_OF_RANGE;
  for (i = 0; i < n; ++i) nav->list[start + i] = points[i];
  nav->count = (uint8_t)(start + n);
  if (!append) {
    nav->index = 0;
    nav->phase = CR_NAV_IDLE;
  }
  return CR_ACK_OK;
}

const cr_waypoint_navigation_settings *cr_waypoint_navigation_defaults(void) { return &defaults; }

int cr_waypoint_control(const cr_waypoint_navigation_settings *s, const cr_waypoint *list, uint8_t count, uint8_t *index,
                        uint8_t *phase, float x, float y, float theta, float *v, float *w, float *distance) {
  float position_tolerance = (float)s->position_tolerance_mm * 1e-3f;
  float heading_tolerance = (float)s->heading_tolerance_mrad * 1e-3f;
  float max_v = (float)s->max_v_mm_s * 1e-3f;
  float max_w = (float)s->max_w_mrad_s * 1e-3f;
  int transitions;

  *v = 0.0f;
  *w = 0.0f;
  if (*index >= count) {
    *phase = CR_NAV_IDLE;
    *distance = 0.0f;
    return 0;
  }
  if (*phase == CR_NAV_IDLE) *phase = CR_NAV_TURN_TO_GOAL;

  /* A phase may finish at once (already facing the goal, already there); the
   * bounded loop moves on within the same tick. */
  for (transitions = 0; transitions < 8; ++transitions) {
    const cr_waypoint *goal = &list[*index];
    float dx = goal->x - x;
    float dy = goal->y - y;
    float rho = sqrtf(dx * dx + dy * dy);
    float bearing_error = cr_wrap_angle(atan2f(dy, dx) - theta);
    *distance = rho;
    if (*phase == CR_NAV_TURN_TO_GOAL) {
      if (rho < position_tolerance) {
        *phase = CR_NAV_TURN_TO_HEADING;
        continue;
      }
      if (fabsf(bearing_error) < heading_tolerance) {
        *phase = CR_NAV_DRIVE;
        continue;
      }
      *w = s->k_heading * bearing_error;
    } else if (*phase == CR_NAV_DRIVE) {
      if (rho < position_tolerance) {
        *phase = CR_NAV_TURN_TO_HEADING;
        continue;
      }
      if (fabsf(bearing_error) > 0.5f * CR_PI) {
        /* Overshot or pushed aside: face the goal again rather than drive away. */
        *phase = CR_NAV_TURN_TO_GOAL;
        continue;
      }
      *v = s->k_rho * rho;
      *w = s->k_alpha * bearing_error;
    } else {
      float heading_error = cr_wrap_angle(goal->theta - theta);
      if (fabsf(heading_error) < heading_tolerance) {
        (*index)++;
        if (*index >= count) {
          *phase = CR_NAV_IDLE;
          *distance = 0.0f;
          return 0;
        }
        *phase = CR_NAV_TURN_TO_GOAL;
        continue;
      }
      *w = s->k_heading * heading_error;
    }
    break;
  }
  *v = cr_clampf(*v, 0.0f, max_v);
  *w = cr_clampf(*w, -max_w, max_w);
  return 1;
}

int cr_navigation_step(cr_robot *robot, float *v, float *w) {
  cr_waypoint_navigation *nav = &robot->waypoint_navigation;
  const cr_dead_reckoning *pose = &robot->dead_reckoning;
  if (!robot->general[CR_MOD_WAYPOINT_NAVIGATION].enable || robot->mode == CR_MODE_MANUAL) {
    *v = 0.0f;
    *w = 0.0f;
    nav->phase = CR_NAV_IDLE;
    nav->distance = 0.0f;
    return 0;
  }
  return cr_waypoint_control(&nav->settings, nav->list, nav->count, &nav->index, &nav->phase, pose->x, pose->y, pose->theta, v,
                             w, &nav->distance);
}

static void refresh_data(cr_robot *robot) {
  cr_waypoint_navigation *nav = &robot->waypoint_navigation;
  nav->data.mode = robot->mode;
  nav->data.phase = nav->phase;
  nav->data.index = nav->index;
  nav->data.count = nav->count;
  nav->data.distance_mm = cr_round_u16(nav->distance * 1e3f);
}

const cr_module_info cr_module_waypoint_navigation = {
    CR_MODULE_COMMON(CR_MOD_WAYPOINT_NAVIGATION, waypoint_navigation),
    .refresh_data = refresh_data,
};
