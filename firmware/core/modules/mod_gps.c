#include "mod_gps.h"

#include "../cr_robot.h"

CR_FITTED_WITH(gps)

/* Zagreb, where the thesis robots ran; the host simulator puts its room there too. */
static const cr_gps_settings defaults = {458150000L, 159819000L};
static const cr_general_settings default_general = {1, 50, 1, 50};

static void acquire(cr_robot *robot) {
  cr_gps_sample sample;
  if (cr_robot_poll_result(robot, CR_MOD_GPS, robot->hal.gps(robot->hal.user, &sample), 0)) robot->gps.sample = sample;
}

static void refresh_data(cr_robot *robot) {
  cr_gps *g = &robot->gps;
  g->data.lat_e7 = g->sample.lat_e7;
  g->data.lon_e7 = g->sample.lon_e7;
  g->data.alt_cm = g->sample.alt_cm;
  g->data.fix = g->sample.fix;
  g->data.satellites = g->sample.satellites;
}

const cr_module_info cr_module_gps = {
    CR_MODULE_COMMON(CR_MOD_GPS, gps),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
};
