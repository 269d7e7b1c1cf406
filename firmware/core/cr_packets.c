#include "cr_packets.h"

#include "cr_module.h"
#include "cr_protocol.h"

static uint8_t module_settings(uint8_t module, const cr_layout *parts[2]) {
  const cr_module_info *info = cr_module_find(module);
  if (!info) return 0;
  parts[0] = &cr_general_settings_layout;
  parts[1] = info->settings_layout;
  return 2;
}

static uint8_t one(const cr_layout *layout, const cr_layout *parts[2]) {
  parts[0] = layout;
  return 1;
}

uint8_t cr_packet_layout(uint8_t header, uint8_t type, const cr_layout *parts[2]) {
  uint8_t i;
  for (i = 0; i < cr_packet_entry_count; ++i)
    if (cr_packet_entries[i].header == header && cr_packet_entries[i].type == type)
      return one(cr_packet_entries[i].layout, parts);
  if (header == CR_HEADER_REPORT) {
    if (type > CR_PT_MODULE_SETTINGS_BASE && type <= CR_PT_MODULE_SETTINGS_BASE + CR_MODULE_COUNT)
      return module_settings((uint8_t)(type - CR_PT_MODULE_SETTINGS_BASE), parts);
    if (type > CR_PT_MODULE_DATA_BASE && type <= CR_PT_MODULE_DATA_BASE + CR_MODULE_COUNT)
      return one(cr_module_find((uint8_t)(type - CR_PT_MODULE_DATA_BASE))->data_layout, parts);
  } else if (type > CR_PT_UPDATE_SETTINGS_BASE && type <= CR_PT_UPDATE_SETTINGS_BASE + CR_MODULE_COUNT) {
    return module_settings((uint8_t)(type - CR_PT_UPDATE_SETTINGS_BASE), parts);
  }
  return 0;
}
