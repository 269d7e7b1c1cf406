#include "cr_commands.h"

#include <string.h>

#include "cr_eeprom.h"
#include "cr_packets.h"
#include "cr_robot.h"

/* Room for any module's settings struct, aligned for its float members. */
typedef union settings_scratch {
  float f[16];
  uint32_t u[16];
  uint8_t bytes[64];
} settings_scratch;

static void acknowledge(cr_robot *robot, uint8_t command, uint8_t module, uint8_t status) {
  cr_ack_payload ack;
  if (!robot->communication.settings.auto_ack) return;
  ack.command = command;
  ack.module = module;
  ack.status = status;
  cr_robot_send_layout_to(robot, robot->communication.settings.ack_destination, CR_PT_ACK, &cr_ack_layout, &ack);
}

/* Decodes a whole command payload with layout into dst; on failure acknowledges it
 * (bad payload: a wrong length; out of range: a value outside its field's range) and
 * returns 0. */
static int decode_command(cr_robot *robot, uint8_t type, uint8_t module, const cr_layout *layout, const uint8_t *payload,
                          uint8_t n, void *dst) {
  cr_reader r;
  cr_decode_status status;
  cr_reader_init(&r, payload, n);
  status = cr_layout_decode(layout, &r, dst);
  if (status == CR_DECODE_BAD_PAYLOAD || cr_reader_remaining(&r)) {
    acknowledge(robot, type, module, CR_ACK_BAD_PAYLOAD);
    return 0;
  }
  if (status != CR_DECODE_OK) {
    acknowledge(robot, type, module, CR_ACK_OUT_OF_RANGE);
    return 0;
  }
  return 1;
}

static uint8_t store(cr_robot *robot) { return cr_eeprom_store(robot) == 0 ? CR_ACK_OK : CR_ACK_STORAGE_FAILED; }

/* Default, Get settings and Get data share their payload and the "0 = all" rule. */
static void module_command(cr_robot *robot, uint8_t type, const uint8_t *payload, uint8_t n) {
  cr_module_command_payload command;
  uint8_t first, last, m, status = CR_ACK_OK;
  /* No field has a range: any failure is a bad payload. */
  if (!decode_command(robot, type, 0, &cr_get_module_settings_layout, payload, n, &command)) return;
  if (command.module != CR_MOD_ALL && !cr_robot_module_fitted(robot, command.module)) {
    acknowledge(robot, type, command.module, CR_ACK_NO_SUCH_MODULE);
    return;
  }
  first = command.module == CR_MOD_ALL ? 1 : command.module;
  last = command.module == CR_MOD_ALL ? CR_MODULE_COUNT : command.module;
  for (m = first; m <= last; ++m) {
    if (!cr_robot_module_fitted(robot, m)) continue;
    if (type == CR_PT_DEFAULT_MODULE_SETTINGS) {
      cr_robot_load_defaults(robot, m);
      cr_robot_settings_changed(robot, m);
    } else if (type == CR_PT_GET_MODULE_SETTINGS) {
      cr_robot_send_settings(robot, m);
    } else {
      cr_robot_send_data(robot, m);
    }
  }
  if (type == CR_PT_DEFAULT_MODULE_SETTINGS) status = store(robot);
  acknowledge(robot, type, command.module, status);
}

static void update_settings(cr_robot *robot, uint8_t type, const uint8_t *payload, uint8_t n) {
  uint8_t module = (uint8_t)(type - CR_PT_UPDATE_SETTINGS_BASE);
  const cr_module_info *info = cr_module_find(module);
  cr_general_settings general;
  settings_scratch specific;
  cr_decode_status general_status, specific_status;
  cr_reader r;
  if (!info || !cr_robot_module_fitted(robot, module)) {
    acknowledge(robot, type, module, CR_ACK_NO_SUCH_MODULE);
    return;
  }
  cr_reader_init(&r, payload, n);
  general_status = cr_layout_decode(&cr_general_settings_layout, &r, &general);
  specific_status = general_status == CR_DECODE_BAD_PAYLOAD ? CR_DECODE_BAD_PAYLOAD
                                                            : cr_layout_decode(info->settings_layout, &r, specific.bytes);
  if (general_status == CR_DECODE_BAD_PAYLOAD || specific_status == CR_DECODE_BAD_PAYLOAD || cr_reader_remaining(&r)) {
    acknowledge(robot, type, module, CR_ACK_BAD_PAYLOAD);
    return;
  }
  /* All or nothing: one bad field rejects the whole update. */
  if (general_status != CR_DECODE_OK || specific_status != CR_DECODE_OK ||
      (info->check_settings && !info->check_settings(robot, specific.bytes))) {
    acknowledge(robot, type, module, CR_ACK_OUT_OF_RANGE);
    return;
  }
  robot->general[module] = general;
  memcpy((uint8_t *)robot + info->settings_offset, specific.bytes, info->settings_size);
  cr_robot_settings_changed(robot, module);
  acknowledge(robot, type, module, store(robot));
}

static void velocity(cr_robot *robot, const uint8_t *payload, uint8_t n) {
  cr_velocity_payload command;
  /* No field has a range: any failure is a bad payload. */
  if (!decode_command(robot, CR_PT_VELOCITY, CR_MOD_VELOCITY_PID, &cr_velocity_layout, payload, n, &command)) return;
  /* Autonomous mode does not take the joystick; the command is accepted but unused. */
  if (robot->mode != CR_MODE_AUTONOMOUS) {
    robot->command_v = (float)command.v_mm_s * 1e-3f;
    robot->command_w = (float)command.w_mrad_s * 1e-3f;
    robot->command_age_ticks = 0;
    robot->command_active = 1;
  }
  acknowledge(robot, CR_PT_VELOCITY, CR_MOD_VELOCITY_PID, CR_ACK_OK);
}

static void mode(cr_robot *robot, const uint8_t *payload, uint8_t n) {
  cr_mode_payload command;
  if (!decode_command(robot, CR_PT_MODE, CR_MOD_WAYPOINT_NAVIGATION, &cr_mode_layout, payload, n, &command)) return;
  if (command.mode != robot->mode) {
    robot->mode = command.mode;
    cr_robot_cancel_velocity(robot);
    robot->waypoint_navigation.phase = CR_NAV_IDLE; /* re-approach the current waypoint */
  }
  acknowledge(robot, CR_PT_MODE, CR_MOD_WAYPOINT_NAVIGATION, CR_ACK_OK);
}

static void waypoints(cr_robot *robot, const uint8_t *payload, uint8_t n) {
  cr_waypoints_payload command;
  cr_waypoint points[CR_WAYPOINTS_PER_PACKET];
  uint8_t i;
  if (!decode_command(robot, CR_PT_WAYPOINTS, CR_MOD_WAYPOINT_NAVIGATION, &cr_waypoints_layout, payload, n, &command)) return;
  for (i = 0; i < command.count; ++i) {
    points[i].x = (float)command.waypoint[i].x_mm * 1e-3f;
    points[i].y = (float)command.waypoint[i].y_mm * 1e-3f;
    points[i].theta = (float)command.waypoint[i].theta_mrad * 1e-3f;
  }
  acknowledge(robot, CR_PT_WAYPOINTS, CR_MOD_WAYPOINT_NAVIGATION,
              cr_navigation_set_waypoints(robot, command.append, points, command.count));
}

void cr_commands_handle(cr_robot *robot, uint8_t src, uint8_t type, const uint8_t *payload, uint8_t n) {
  (void)src; /* replies go to the configured destinations, not to the sender */
  switch (type) {
    case CR_PT_DEFAULT_MODULE_SETTINGS:
    case CR_PT_GET_MODULE_SETTINGS:
    case CR_PT_GET_MODULE_DATA: module_command(robot, type, payload, n); return;
    case CR_PT_VELOCITY: velocity(robot, payload, n); return;
    case CR_PT_MODE: mode(robot, payload, n); return;
    case CR_PT_WAYPOINTS: waypoints(robot, payload, n); return;
    default: break;
  }
  if (type > CR_PT_UPDATE_SETTINGS_BASE && type <= CR_PT_UPDATE_SETTINGS_BASE + CR_MODULE_COUNT) {
    update_settings(robot, type, payload, n);
    return;
  }
  acknowledge(robot, type, 0, CR_ACK_UNKNOWN_COMMAND);
}
