#include "cr_robot.h"

#include <string.h>

#include "cr_commands.h"
#include "cr_eeprom.h"
#include "cr_packets.h"

/* A queued command: source, type, payload length, payload. */
#define COMMAND_RECORD_HEADER 3u

uint8_t cr_robot_id(const cr_robot *robot) { return robot->communication.settings.robot_id; }

uint8_t cr_robot_tick_ms(const cr_robot *robot) { return robot->communication.settings.tick_ms; }

float cr_robot_tick_seconds(const cr_robot *robot) { return (float)robot->communication.settings.tick_ms * 1e-3f; }

int cr_robot_module_fitted(const cr_robot *robot, uint8_t module) {
  return module >= 1 && module <= CR_MODULE_COUNT && (robot->module_mask & ((uint32_t)1u << module)) != 0;
}

static void *settings_of(cr_robot *robot, const cr_module_info *info) { return (uint8_t *)robot + info->settings_offset; }

/* ---- reports ---- */

int cr_robot_queue_report(cr_robot *robot, uint8_t dst, uint8_t type, const uint8_t *payload, uint16_t n) {
  uint16_t length = cr_frame_build(robot->frame_scratch, CR_HEADER_REPORT, dst, cr_robot_id(robot), type, payload, n);
  if (length == 0 || !cr_record_queue_push(&robot->reports, robot->frame_scratch, length)) {
    robot->tx_dropped++;
    robot->overflow_pending = 1;
    return 0;
  }
  return 1;
}

void cr_robot_report_error(cr_robot *robot, uint8_t module, uint8_t code, uint16_t detail) {
  cr_error_payload error;
  error.module = module;
  error.code = code;
  error.detail = detail;
  cr_robot_send_layout(robot, CR_PT_ERROR, &cr_error_layout, &error);
}

int cr_robot_poll_result(cr_robot *robot, uint8_t module, int status, uint16_t detail) {
  cr_module_runtime *rt = &robot->runtime[module];
  uint16_t bit = (uint16_t)(1u << (detail % 16u));
  if (status == 0) {
    rt->failing_mask = (uint16_t)(rt->failing_mask & ~bit);
    if (rt->failing_mask == 0) rt->consecutive_failures = 0;
    return 1;
  }
  rt->consecutive_failures++;
  if (!(rt->failing_mask & bit) || rt->consecutive_failures % CR_POLL_FAILURE_REPEAT == 0)
    cr_robot_report_error(robot, module, CR_ERR_POLL_FAILED, detail);
  rt->failing_mask = (uint16_t)(rt->failing_mask | bit);
  return 0;
}

int cr_robot_send_layout_to(cr_robot *robot, uint8_t dst, uint8_t type, const cr_layout *layout, const void *payload_struct) {
  cr_writer w;
  cr_writer_init(&w, robot->payload_scratch, CR_MAX_PAYLOAD);
  cr_layout_encode(layout, payload_struct, &w);
  if (w.overflow) {
    robot->tx_dropped++;
    return 0;
  }
  return cr_robot_queue_report(robot, dst, type, robot->payload_scratch, w.length);
}

void cr_robot_send_layout(cr_robot *robot, uint8_t type, const cr_layout *layout, const void *payload_struct) {
  cr_robot_send_layout_to(robot, robot->communication.settings.report_destination, type, layout, payload_struct);
}

void cr_robot_send_settings(cr_robot *robot, uint8_t module) {
  const cr_module_info *info = cr_module_find(module);
  cr_writer w;
  if (!info) return;
  cr_writer_init(&w, robot->payload_scratch, CR_MAX_PAYLOAD);
  cr_layout_encode(&cr_general_settings_layout, &robot->general[module], &w);
  cr_layout_encode(info->settings_layout, settings_of(robot, info), &w);
  cr_robot_queue_report(robot, robot->communication.settings.report_destination, (uint8_t)(CR_PT_MODULE_SETTINGS_BASE + module),
                        robot->payload_scratch, w.length);
}

void cr_robot_send_data(cr_robot *robot, uint8_t module) {
  const cr_module_info *info = cr_module_find(module);
  if (!info) return;
  if (info->send_data) {
    info->send_data(robot);
    return;
  }
  if (info->refresh_data) info->refresh_data(robot);
  cr_robot_send_layout(robot, (uint8_t)(CR_PT_MODULE_DATA_BASE + module), info->data_layout,
                       (const uint8_t *)robot + info->data_offset);
}

static void send_boot_up(cr_robot *robot) {
  cr_boot_up_payload boot;
  uint8_t bytes[10];
  cr_writer w;
  boot.firmware_version = CR_FIRMWARE_VERSION;
  boot.robot_class = CR_ROBOT_CLASS_GROUND;
  boot.module_mask = robot->module_mask;
  boot.tick_ms = cr_robot_tick_ms(robot);
  boot.boot_count = robot->boot_count;
  cr_writer_init(&w, bytes, sizeof bytes);
  cr_layout_encode(&cr_boot_up_layout, &boot, &w);
  cr_robot_queue_report(robot, robot->communication.settings.report_destination, CR_PT_BOOT_UP, bytes, w.length);
}

/* Writes queued frames until the link stops taking bytes; a partly written frame is
 * finished first next time, so frames never interleave. */
static void drain_reports(cr_robot *robot) {
  for (;;) {
    size_t remaining, accepted;
    if (robot->tx_frame_sent >= robot->tx_frame_length) {
      uint16_t length = cr_record_queue_pop(&robot->reports, robot->tx_frame, CR_MAX_FRAME);
      if (length == 0) return;
      robot->tx_frame_length = length;
      robot->tx_frame_sent = 0;
    }
    remaining = (size_t)(robot->tx_frame_length - robot->tx_frame_sent);
    accepted = robot->hal.write(robot->hal.user, robot->tx_frame + robot->tx_frame_sent, remaining);
    if (accepted > remaining) accepted = remaining;
    robot->tx_frame_sent = (uint16_t)(robot->tx_frame_sent + accepted);
    if (robot->tx_frame_sent < robot->tx_frame_length) return;
    robot->tx_packets++;
  }
}

/* ---- settings ---- */

void cr_robot_load_defaults(cr_robot *robot, uint8_t module) {
  const cr_module_info *info = cr_module_find(module);
  if (!info) return;
  robot->general[module] = *info->default_general;
  memcpy(settings_of(robot, info), info->default_settings, info->settings_size);
  if (module == CR_MOD_COMMUNICATION) robot->communication.settings.robot_id = robot->start_id;
}

void cr_robot_settings_changed(cr_robot *robot, uint8_t module) {
  const cr_module_info *info = cr_module_find(module);
  cr_module_runtime *rt = &robot->runtime[module];
  if (!info) return;
  rt->scan_countdown = robot->general[module].scan_interval;
  rt->report_countdown = robot->general[module].report_interval;
  if (info->settings_changed) info->settings_changed(robot);
}

void cr_robot_cancel_velocity(cr_robot *robot) {
  robot->command_active = 0;
  robot->command_v = 0.0f;
  robot->command_w = 0.0f;
}

/* ---- start-up ---- */

static void on_command_frame(void *context, const cr_packet *packet) {
  cr_robot *robot = (cr_robot *)context;
  uint8_t record[COMMAND_RECORD_HEADER + CR_MAX_PAYLOAD];
  record[0] = packet->src;
  record[1] = packet->type;
  record[2] = packet->payload_length;
  memcpy(record + COMMAND_RECORD_HEADER, packet->payload, packet->payload_length);
  if (cr_record_queue_push(&robot->commands, record, (uint16_t)(COMMAND_RECORD_HEADER + packet->payload_length)))
    robot->rx_packets++;
  else
    robot->rx_command_overflow++;
}

void cr_robot_init(cr_robot *robot, const cr_hal *hal, uint8_t id) {
  uint8_t m;
  memset(robot, 0, sizeof *robot);
  robot->hal = *hal;
  robot->start_id = id != 0 ? id : 1;
  for (m = 1; m <= CR_MODULE_COUNT; ++m) {
    const cr_module_info *info = cr_module_find(m);
    if (!info->fitted || info->fitted(hal)) robot->module_mask |= (uint32_t)1u << m;
    cr_robot_load_defaults(robot, m);
  }
  cr_record_queue_init(&robot->commands, robot->command_storage, CR_COMMAND_QUEUE_BYTES);
  cr_record_queue_init(&robot->reports, robot->report_storage, CR_REPORT_QUEUE_BYTES);

  robot->eeprom_status = cr_eeprom_load(robot);
  if (robot->eeprom_status != 0) {
    for (m = 1; m <= CR_MODULE_COUNT; ++m) cr_robot_load_defaults(robot, m);
    robot->boot_count = 0;
  }
  if (id != 0) robot->communication.settings.robot_id = id;
  robot->boot_count++;
  cr_framer_init(&robot->framer, CR_HEADER_COMMAND, cr_robot_id(robot));
  for (m = 1; m <= CR_MODULE_COUNT; ++m) cr_robot_settings_changed(robot, m);
  robot->mode = CR_MODE_MANUAL;
  robot->boot_ms = hal->now_ms(hal->user);
  /* Odometry counts from start-up: take the encoders' starting values now. */
  if (hal->encoders && hal->encoders(hal->user, &robot->encoder_left_last, &robot->encoder_right_last) == 0)
    robot->encoders_primed = 1;

  send_boot_up(robot);
  if (robot->eeprom_status > 0) cr_robot_report_error(robot, 0, CR_ERR_EEPROM_CORRUPT, (uint16_t)robot->eeprom_status);
  /* boot_count must reach the EEPROM on every start, defaults included. */
  if (cr_eeprom_store(robot) != 0) cr_robot_report_error(robot, 0, CR_ERR_EEPROM_CORRUPT, CR_EEPROM_FAULT_READ);
  drain_reports(robot);
}

void cr_robot_receive(cr_robot *robot, const uint8_t *bytes, size_t n) {
  cr_framer_feed_at(&robot->framer, robot->hal.now_ms(robot->hal.user), bytes, n, on_command_frame, robot);
}

void cr_robot_receive_end(cr_robot *robot) { cr_framer_resync(&robot->framer, on_command_frame, robot); }

/* ---- the control loop ---- */

static void read_encoders(cr_robot *robot) {
  int32_t left, right, delta_left, delta_right;
  if (!robot->hal.encoders) return;
  if (!cr_robot_poll_result(robot, CR_MOD_DEAD_RECKONING, robot->hal.encoders(robot->hal.user, &left, &right), 0)) return;
  if (!robot->encoders_primed) {
    robot->encoder_left_last = left;
    robot->encoder_right_last = right;
    robot->encoders_primed = 1;
  }
  /* Unsigned subtraction: the counters may wrap. */
  delta_left = (int32_t)((uint32_t)left - (uint32_t)robot->encoder_left_last);
  delta_right = (int32_t)((uint32_t)right - (uint32_t)robot->encoder_right_last);
  robot->encoder_left_last = left;
  robot->encoder_right_last = right;
  if (robot->general[CR_MOD_DEAD_RECKONING].enable) cr_dead_reckoning_add_counts(robot, delta_left, delta_right);
  cr_velocity_pid_add_counts(robot, delta_left, delta_right);
}

static void input_phase(cr_robot *robot) {
  uint8_t m;
  read_encoders(robot);
  for (m = 1; m <= CR_MODULE_COUNT; ++m) {
    const cr_module_info *info = cr_module_find(m);
    cr_module_runtime *rt = &robot->runtime[m];
    rt->due = 0;
    if (!cr_robot_module_fitted(robot, m) || !robot->general[m].enable) continue;
    if (rt->scan_countdown > 1) {
      rt->scan_countdown--;
      continue;
    }
    rt->scan_countdown = robot->general[m].scan_interval;
    rt->due = 1;
    if (info->acquire) info->acquire(robot);
  }
}

static void processing_phase(cr_robot *robot) {
  uint8_t record[COMMAND_RECORD_HEADER + CR_MAX_PAYLOAD];
  uint16_t length;
  uint16_t timeout_ticks = (uint16_t)((CR_VELOCITY_TIMEOUT_MS + cr_robot_tick_ms(robot) - 1u) / cr_robot_tick_ms(robot));
  while ((length = cr_record_queue_pop(&robot->commands, record, sizeof record)) >= COMMAND_RECORD_HEADER)
    cr_commands_handle(robot, record[0], record[1], record + COMMAND_RECORD_HEADER, record[2]);

  if (robot->command_active && ++robot->command_age_ticks >= timeout_ticks) cr_robot_cancel_velocity(robot);

  if (cr_robot_module_fitted(robot, CR_MOD_VELOCITY_PID) &&
      (robot->runtime[CR_MOD_VELOCITY_PID].due || !robot->general[CR_MOD_VELOCITY_PID].enable))
    cr_velocity_pid_update(robot);
  if (robot->runtime[CR_MOD_DEAD_RECKONING].due) cr_dead_reckoning_update(robot);
}

/* Who drives: the operator's velocity command or the waypoint navigation, by mode. */
static void choose_velocity(cr_robot *robot) {
  float v = 0.0f, w = 0.0f, nav_v, nav_w;
  int navigating = cr_navigation_step(robot, &nav_v, &nav_w) && !robot->bumpers.holding;
  switch (robot->mode) {
    case CR_MODE_MANUAL:
      if (robot->command_active) {
        v = robot->command_v;
        w = robot->command_w;
      }
      break;
    case CR_MODE_SEMI_AUTONOMOUS:
      if (robot->command_active) {
        v = robot->command_v;
        w = robot->command_w;
      } else if (navigating) {
        v = nav_v;
        w = nav_w;
      }
      break;
    default:
      if (navigating) {
        v = cr_obstacle_avoidance_limit(robot, nav_v);
        w = nav_w;
      }
      break;
  }
  robot->target_v = v;
  robot->target_w = w;
  cr_velocity_pid_set_body_velocity(robot, v, w);
}

static void periodic_reports(cr_robot *robot) {
  uint8_t m;
  for (m = 1; m <= CR_MODULE_COUNT; ++m) {
    const cr_module_info *info = cr_module_find(m);
    cr_module_runtime *rt = &robot->runtime[m];
    const cr_general_settings *g = &robot->general[m];
    if (!cr_robot_module_fitted(robot, m) || !g->enable || !g->auto_report) continue;
    if (rt->report_countdown > 1) {
      rt->report_countdown--;
      continue;
    }
    if (info->report_due && !info->report_due(robot)) continue; /* stays due until there is news */
    rt->report_countdown = g->report_interval;
    cr_robot_send_data(robot, m);
  }
  /* Tell the coordinator about lost reports once there is room to say so. */
  if (robot->overflow_pending && cr_record_queue_free(&robot->reports) >= 2u + CR_FRAME_OVERHEAD + 4u) {
    robot->overflow_pending = 0;
    cr_robot_report_error(robot, CR_MOD_COMMUNICATION, CR_ERR_QUEUE_OVERFLOW,
                          (uint16_t)(robot->tx_dropped > 0xFFFFu ? 0xFFFFu : robot->tx_dropped));
  }
}

/* Streamed reports go after the periodic ones, into whatever room those left. */
static void flush_streams(cr_robot *robot) {
  uint8_t m;
  for (m = 1; m <= CR_MODULE_COUNT; ++m) {
    const cr_module_info *info = cr_module_find(m);
    if (info->flush && cr_robot_module_fitted(robot, m) && robot->general[m].enable) info->flush(robot);
  }
}

static void output_phase(cr_robot *robot) {
  cr_motor_driver_apply(robot);
  choose_velocity(robot);
  drain_reports(robot); /* make room (command replies) before this tick's reports */
  periodic_reports(robot);
  flush_streams(robot);
  drain_reports(robot);
}

void cr_robot_tick(cr_robot *robot) {
  robot->tick_count++;
  /* Before the processing phase, so a command freed from behind a stray header is handled now. */
  cr_framer_idle(&robot->framer, robot->hal.now_ms(robot->hal.user), on_command_frame, robot);
  input_phase(robot);
  processing_phase(robot);
  output_phase(robot);
}
