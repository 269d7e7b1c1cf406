/* Waypoint navigation: the three-phase controller of SPEC §9 (turn to the goal,
 * drive with the polar controller, turn to the waypoint heading). */
#ifndef MOD_WAYPOINT_NAVIGATION_H
#define MOD_WAYPOINT_NAVIGATION_H

#include "../cr_config.h"
#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_waypoint_navigation_settings {
  float k_rho, k_alpha, k_heading;
  uint16_t position_tolerance_mm;
  uint16_t heading_tolerance_mrad;
  uint16_t max_v_mm_s;
  uint16_t max_w_mrad_s;
} cr_waypoint_navigation_settings;

typedef struct cr_waypoint_navigation_data {
  uint8_t mode;
  uint8_t phase;
  uint8_t index;
  uint8_t count;
  uint16_t distance_mm;
} cr_waypoint_navigation_data;

enum cr_nav_phase { CR_NAV_IDLE = 0, CR_NAV_TURN_TO_GOAL = 1, CR_NAV_DRIVE = 2, CR_NAV_TURN_TO_HEADING = 3 };

typedef struct cr_waypoint {
  float x, y, theta; /* m, m, rad */
} cr_waypoint;

typedef struct cr_waypoint_navigation {
  cr_waypoint_navigation_settings settings;
  cr_waypoint_navigation_data data;
  cr_waypoint list[CR_MAX_WAYPOINTS];
  uint8_t count;
  uint8_t index; /* the waypoint being approached; == count when done */
  uint8_t phase;
  float distance; /* to the current waypoint, m */
} cr_waypoint_navigation;

extern const cr_module_info cr_module_waypoint_navigation;

/* Replaces (append = 0) or extends the list; returns a cr_ack_status. */
uint8_t cr_navigation_set_waypoints(struct cr_robot *robot, uint8_t append, const cr_waypoint *points, uint8_t n);
/* Output phase: the velocity that moves towards the current waypoint. Returns 0 (and
 * zero velocity) when there is nothing to do. */
int cr_navigation_step(struct cr_robot *robot, float *v, float *w);

/* The three-phase controller itself, on a pose (x, y, theta) in the frame of the list:
 * moves *index on past the waypoints reached and *phase through the phases, and gives the
 * velocity; returns 0 (and zero velocity) once the list is done. cr_navigation_step runs
 * it on the firmware's dead reckoning; a coordinator runs it for a robot that has no
 * waypoint module of its own (core/runtime/coordinator_navigation). */
int cr_waypoint_control(const cr_waypoint_navigation_settings *settings, const cr_waypoint *list, uint8_t count, uint8_t *index,
                        uint8_t *phase, float x, float y, float theta, float *v, float *w, float *distance);
/* The module's default settings (gains, tolerances, speed limits). */
const cr_waypoint_navigation_settings *cr_waypoint_navigation_defaults(void);

#ifdef __cplusplus
}
#endif
#endif
