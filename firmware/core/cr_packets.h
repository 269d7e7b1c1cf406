/* Payload structs and layouts of the packets that belong to no module: BootUp, Ack,
 * Error and the general commands. cr_packet_layout() finds the layout of any packet,
 * module packets included, so hosts and tests can encode and decode by type. */
#ifndef CR_PACKETS_H
#define CR_PACKETS_H

#include "cr_layout.h"
#include "cr_layout_tables.h" /* the layouts cr_<packet>_layout, generated from the layout file */

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_boot_up_payload {
  uint16_t firmware_version;
  uint8_t robot_class;
  uint32_t module_mask;
  uint8_t tick_ms;
  uint16_t boot_count;
} cr_boot_up_payload;

typedef struct cr_ack_payload {
  uint8_t command;
  uint8_t module;
  uint8_t status;
} cr_ack_payload;

typedef struct cr_error_payload {
  uint8_t module;
  uint8_t code;
  uint16_t detail;
} cr_error_payload;

/* DefaultModuleSettings, GetModuleSettings and GetModuleData. */
typedef struct cr_module_command_payload {
  uint8_t module;
} cr_module_command_payload;
/* The structs as the generated tables name them (cr_<packet>_payload). */
typedef cr_module_command_payload cr_default_module_settings_payload;
typedef cr_module_command_payload cr_get_module_settings_payload;
typedef cr_module_command_payload cr_get_module_data_payload;

typedef struct cr_velocity_payload {
  int16_t v_mm_s;
  int16_t w_mrad_s;
} cr_velocity_payload;

typedef struct cr_mode_payload {
  uint8_t mode;
} cr_mode_payload;

#define CR_WAYPOINTS_PER_PACKET 25u /* (253 - 2) / 10 */

typedef struct cr_waypoint_wire {
  int32_t x_mm;
  int32_t y_mm;
  int16_t theta_mrad;
} cr_waypoint_wire;

typedef struct cr_waypoints_payload {
  uint8_t append;
  uint8_t count;
  cr_waypoint_wire waypoint[CR_WAYPOINTS_PER_PACKET];
} cr_waypoints_payload;

/* The layout of packet `type` in the given direction (header CR_HEADER_REPORT or
 * CR_HEADER_COMMAND) as up to two consecutive parts: module settings packets are the
 * general settings followed by the module's own. Returns the number of parts (0 when
 * the type is unknown). */
uint8_t cr_packet_layout(uint8_t header, uint8_t type, const cr_layout *parts[2]);

#ifdef __cplusplus
}
#endif
#endif
