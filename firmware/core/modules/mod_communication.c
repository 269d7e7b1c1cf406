#include "mod_communication.h"

#include "../cr_robot.h"

/* robot_id is replaced by the start-up ID when the defaults are loaded. */
static const cr_communication_settings defaults = {1, 0, 0, 1, 20};
static const cr_general_settings default_general = {1, 1, 0, 50};

static void refresh_data(cr_robot *robot) {
  cr_communication_data *d = &robot->communication.data;
  const cr_framer_stats *rx = &robot->framer.stats;
  d->rx_packets = (uint16_t)robot->rx_packets;
  /* Frames for other robots are not errors on a shared radio: not counted here. */
  d->rx_rejected = (uint16_t)(rx->bad_checksum + rx->bad_size + rx->truncated + robot->rx_command_overflow);
  d->tx_packets = (uint16_t)robot->tx_packets;
  d->tx_dropped = (uint16_t)robot->tx_dropped;
  d->uptime_ms = robot->hal.now_ms(robot->hal.user) - robot->boot_ms;
}

static void settings_changed(cr_robot *robot) { robot->framer.own_id = robot->communication.settings.robot_id; }

const cr_module_info cr_module_communication = {
    CR_MODULE_COMMON(CR_MOD_COMMUNICATION, communication),
    .refresh_data = refresh_data,
    .settings_changed = settings_changed,
};
