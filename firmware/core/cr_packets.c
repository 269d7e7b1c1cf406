#include "cr_packets.h"

#include "cr_module.h"
#include "cr_protocol.h"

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
