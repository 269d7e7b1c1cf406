#include "cr_packets.h"

#include "cr_module.h"
#include "cr_protocol.h"

#define P cr_boot_up_payload
static const cr_field boot_up_fields[] = {
    CR_FIELD(P, firmware_version, "firmware_version", CR_T_U16, 0),
    CR_FIELD(P, robot_class, "robot_class", CR_T_U8, 0),
    CR_FIELD(P, module_mask, "module_mask", CR_T_U32, 0),
    CR_FIELD(P, tick_ms, "tick_ms", CR_T_U8, 0),
    CR_FIELD(P, boot_count, "boot_count", CR_T_U16, 0),
};
#undef P
#define P cr_ack_payload
static const cr_field ack_fields[] = {
    CR_FIELD(P, command, "command", CR_T_U8, 0),
    CR_FIELD(P, module, "module", CR_T_U8, 0),
    CR_FIELD(P, status, "status", CR_T_U8, 0),
};
#undef P
#define P cr_error_payload
static const cr_field error_fields[] = {
    CR_FIELD(P, module, "module", CR_T_U8, 0),
    CR_FIELD(P, code, "code", CR_T_U8, 0),
    CR_FIELD(P, detail, "detail", CR_T_U16, 0),
};
#undef P
#define P cr_module_command_payload
static const cr_field module_command_fields[] = {
    CR_FIELD(P, module, "module", CR_T_U8, 0),
};
#undef P
#define P cr_velocity_payload
static const cr_field velocity_fields[] = {
    CR_FIELD(P, v_mm_s, "v", CR_T_I16, -3),
    CR_FIELD(P, w_mrad_s, "w", CR_T_I16, -3),
};
#undef P
#define P cr_mode_payload
static const cr_field mode_fields[] = {
    CR_FIELD_RANGE(P, mode, "mode", CR_T_U8, 0, 0, 2), /* the enum's values */
};
#undef P
#define P cr_waypoint_wire
static const cr_field waypoint_fields[] = {
    CR_FIELD(P, x_mm, "x", CR_T_I32, -3),
    CR_FIELD(P, y_mm, "y", CR_T_I32, -3),
    CR_FIELD(P, theta_mrad, "theta", CR_T_I16, -3),
};
#undef P
#define P cr_waypoints_payload
static const cr_field waypoints_fields[] = {
    CR_FIELD_RANGE(P, append, "append", CR_T_U8, 0, 0, 1),
    CR_FIELD(P, count, "count", CR_T_U8, 0),
    CR_GROUP_COUNTED(P, waypoint, "waypoint", count, waypoint_fields, 3),
};
#undef P

const cr_layout cr_boot_up_layout = CR_LAYOUT("BootUp", boot_up_fields);
const cr_layout cr_ack_layout = CR_LAYOUT("Ack", ack_fields);
const cr_layout cr_error_layout = CR_LAYOUT("Error", error_fields);
const cr_layout cr_default_module_settings_layout = CR_LAYOUT("DefaultModuleSettings", module_command_fields);
const cr_layout cr_get_module_settings_layout = CR_LAYOUT("GetModuleSettings", module_command_fields);
const cr_layout cr_get_module_data_layout = CR_LAYOUT("GetModuleData", module_command_fields);
const cr_layout cr_velocity_layout = CR_LAYOUT("Velocity", velocity_fields);
const cr_layout cr_mode_layout = CR_LAYOUT("Mode", mode_fields);
const cr_layout cr_waypoints_layout = CR_LAYOUT("Waypoints", waypoints_fields);

static uint8_t module_settings(uint8_t module, const cr_layout *parts[2])
{
    const cr_module_info *info = cr_module_find(module);
    if (!info)
        return 0;
    parts[0] = &cr_general_settings_layout;
    parts[1] = info->settings_layout;
    return 2;
}

static uint8_t one(const cr_layout *layout, const cr_layout *parts[2])
{
    parts[0] = layout;
    return 1;
}

uint8_t cr_packet_layout(uint8_t header, uint8_t type, const cr_layout *parts[2])
{
    if (header == CR_HEADER_REPORT) {
        if (type == CR_PT_BOOT_UP)
            return one(&cr_boot_up_layout, parts);
        if (type == CR_PT_ACK)
            return one(&cr_ack_layout, parts);
        if (type == CR_PT_ERROR)
            return one(&cr_error_layout, parts);
        if (type > CR_PT_MODULE_SETTINGS_BASE && type <= CR_PT_MODULE_SETTINGS_BASE + CR_MODULE_COUNT)
            return module_settings((uint8_t)(type - CR_PT_MODULE_SETTINGS_BASE), parts);
        if (type > CR_PT_MODULE_DATA_BASE && type <= CR_PT_MODULE_DATA_BASE + CR_MODULE_COUNT)
            return one(cr_module_find((uint8_t)(type - CR_PT_MODULE_DATA_BASE))->data_layout, parts);
        return 0;
    }
    switch (type) {
    case CR_PT_DEFAULT_MODULE_SETTINGS:
        return one(&cr_default_module_settings_layout, parts);
    case CR_PT_GET_MODULE_SETTINGS:
        return one(&cr_get_module_settings_layout, parts);
    case CR_PT_GET_MODULE_DATA:
        return one(&cr_get_module_data_layout, parts);
    case CR_PT_VELOCITY:
        return one(&cr_velocity_layout, parts);
    case CR_PT_MODE:
        return one(&cr_mode_layout, parts);
    case CR_PT_WAYPOINTS:
        return one(&cr_waypoints_layout, parts);
    default:
        break;
    }
    if (type > CR_PT_UPDATE_SETTINGS_BASE && type <= CR_PT_UPDATE_SETTINGS_BASE + CR_MODULE_COUNT)
        return module_settings((uint8_t)(type - CR_PT_UPDATE_SETTINGS_BASE), parts);
    return 0;
}
