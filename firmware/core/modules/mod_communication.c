#include "mod_communication.h"

#include "../cr_robot.h"

#define S cr_communication_settings
static const cr_field settings_fields[] = {
    CR_FIELD_RANGE(S, robot_id, "robot_id", CR_T_U8, 0, 1, 255),
    CR_FIELD(S, report_destination, "report_destination", CR_T_U8, 0),
    CR_FIELD(S, ack_destination, "ack_destination", CR_T_U8, 0),
    CR_FIELD_RANGE(S, auto_ack, "auto_ack", CR_T_U8, 0, 0, 1),
    CR_FIELD_RANGE(S, tick_ms, "tick_ms", CR_T_U8, 0, 5, 100),
};
#undef S
#define D cr_communication_data
static const cr_field data_fields[] = {
    CR_FIELD(D, rx_packets, "rx_packets", CR_T_U16, 0),
    CR_FIELD(D, rx_rejected, "rx_rejected", CR_T_U16, 0),
    CR_FIELD(D, tx_packets, "tx_packets", CR_T_U16, 0),
    CR_FIELD(D, tx_dropped, "tx_dropped", CR_T_U16, 0),
    CR_FIELD(D, uptime_ms, "uptime", CR_T_U32, -3),
};
#undef D
CR_MODULE_LAYOUTS(communication);

/* robot_id is replaced by the start-up ID when the defaults are loaded. */
static const cr_communication_settings defaults = {1, 0, 0, 1, 20};
static const cr_general_settings default_general = {1, 1, 0, 50};

static void refresh_data(cr_robot *robot)
{
    cr_communication_data *d = &robot->communication.data;
    const cr_framer_stats *rx = &robot->framer.stats;
    d->rx_packets = (uint16_t)robot->rx_packets;
    /* Frames for other robots are not errors on a shared radio: not counted here. */
    d->rx_rejected = (uint16_t)(rx->bad_checksum + rx->bad_size + robot->rx_command_overflow);
    d->tx_packets = (uint16_t)robot->tx_packets;
    d->tx_dropped = (uint16_t)robot->tx_dropped;
    d->uptime_ms = robot->hal.now_ms(robot->hal.user) - robot->boot_ms;
}

static void settings_changed(cr_robot *robot)
{
    robot->framer.own_id = robot->communication.settings.robot_id;
}

const cr_module_info cr_module_communication = {
    CR_MODULE_COMMON(CR_MOD_COMMUNICATION, communication),
    .refresh_data = refresh_data,
    .settings_changed = settings_changed,
};
