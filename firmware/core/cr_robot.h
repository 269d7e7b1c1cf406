/* The robot: one context holding every module, queue and counter, so any number of
 * robots can run in one process. Drive it with cr_robot_receive() for incoming bytes
 * and cr_robot_tick() once per system tick. */
#ifndef CR_ROBOT_H
#define CR_ROBOT_H

#include <stddef.h>
#include <stdint.h>

#include "cr_config.h"
#include "cr_frame.h"
#include "cr_hal.h"
#include "cr_module.h"
#include "cr_protocol.h"
#include "cr_record_queue.h"
#include "modules/mod_battery.h"
#include "modules/mod_bumpers.h"
#include "modules/mod_communication.h"
#include "modules/mod_compass.h"
#include "modules/mod_depth_camera.h"
#include "modules/mod_dead_reckoning.h"
#include "modules/mod_gps.h"
#include "modules/mod_imu.h"
#include "modules/mod_infrared.h"
#include "modules/mod_laser.h"
#include "modules/mod_motor_driver.h"
#include "modules/mod_obstacle_avoidance.h"
#include "modules/mod_range_bearing.h"
#include "modules/mod_ultrasonic.h"
#include "modules/mod_velocity_pid.h"
#include "modules/mod_vision_heading.h"
#include "modules/mod_waypoint_navigation.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_module_runtime {
  uint8_t scan_countdown;
  uint8_t report_countdown;
  uint8_t due;           /* acquisition due in this tick */
  uint16_t failing_mask; /* bit (detail % 16) set while that part of the module fails */
  uint16_t consecutive_failures;
} cr_module_runtime;

typedef struct cr_robot {
  cr_hal hal;
  uint8_t start_id;     /* ID given at start-up; the default robot_id */
  uint32_t module_mask; /* bit m set when module m is fitted */
  uint16_t boot_count;
  uint32_t boot_ms;
  uint32_t tick_count;
  uint8_t mode;
  int eeprom_status; /* result of the load at start-up (see cr_eeprom_load) */

  cr_general_settings general[CR_MODULE_COUNT + 1]; /* index = module ID */
  cr_module_runtime runtime[CR_MODULE_COUNT + 1];

  cr_framer framer;
  cr_record_queue commands;
  uint8_t command_storage[CR_COMMAND_QUEUE_BYTES];
  cr_record_queue reports;
  uint8_t report_storage[CR_REPORT_QUEUE_BYTES];
  uint8_t tx_frame[CR_MAX_FRAME]; /* the frame being written out */
  uint16_t tx_frame_length;
  uint16_t tx_frame_sent;
  uint32_t rx_packets;
  uint32_t rx_command_overflow;
  uint32_t tx_packets;
  uint32_t tx_dropped;
  uint8_t overflow_pending; /* an Error queue_overflow waits for room */
  uint8_t payload_scratch[CR_MAX_PAYLOAD];
  uint8_t frame_scratch[CR_MAX_FRAME];

  int32_t encoder_left_last, encoder_right_last;
  uint8_t encoders_primed;

  /* Latest velocity command and how long ago it arrived. */
  float command_v, command_w;
  uint16_t command_age_ticks;
  uint8_t command_active;
  float target_v, target_w; /* what the wheels are asked to do */

  cr_communication communication;
  cr_dead_reckoning dead_reckoning;
  cr_motor_driver motor_driver;
  cr_velocity_pid velocity_pid;
  cr_ultrasonic ultrasonic;
  cr_compass compass;
  cr_infrared infrared;
  cr_bumpers bumpers;
  cr_imu imu;
  cr_battery battery;
  cr_waypoint_navigation waypoint_navigation;
  cr_obstacle_avoidance obstacle_avoidance;
  cr_gps gps;
  cr_laser laser;
  cr_depth_camera depth_camera;
  cr_range_bearing range_bearing;
  cr_vision_heading vision_heading;
} cr_robot;

/* Start-up: module init, settings from EEPROM (defaults when blank or corrupt),
 * boot_count stored, boot-up report sent. id != 0 overrides the stored robot_id. */
void cr_robot_init(cr_robot *robot, const cr_hal *hal, uint8_t id);
/* Incoming bytes from the link, in any chunking. Accepted commands are queued for the
 * next tick's processing phase. */
void cr_robot_receive(cr_robot *robot, const uint8_t *bytes, size_t n);
/* The bytes received so far were one whole message (a UDP datagram): an incomplete
 * frame in the receiver is abandoned at once, complete frames inside it kept. */
void cr_robot_receive_end(cr_robot *robot);
/* One system tick: input, processing and output phase. */
void cr_robot_tick(cr_robot *robot);

uint8_t cr_robot_id(const cr_robot *robot);
uint8_t cr_robot_tick_ms(const cr_robot *robot);
int cr_robot_module_fitted(const cr_robot *robot, uint8_t module);

/* ---- for the modules and the command handler ---- */

/* Builds a report frame and queues it; on a full queue counts tx_dropped. Returns 1 when queued. */
int cr_robot_queue_report(cr_robot *robot, uint8_t dst, uint8_t type, const uint8_t *payload, uint16_t n);
void cr_robot_report_error(cr_robot *robot, uint8_t module, uint8_t code, uint16_t detail);
/* Records the result of a sensor poll (status 0 = success); failures are reported
 * rate-limited. Returns 1 when the poll succeeded:
 *   if (!cr_robot_poll_result(robot, CR_MOD_IMU, robot->hal.imu(robot->hal.user, &s), 0)) return; */
int cr_robot_poll_result(cr_robot *robot, uint8_t module, int status, uint16_t detail);
void cr_robot_send_settings(cr_robot *robot, uint8_t module);
void cr_robot_send_data(cr_robot *robot, uint8_t module);
/* Encodes payload_struct with layout as a report of type to dst (Acks) and queues it;
 * counts tx_dropped when it does not fit a payload or the queue. Returns 1 when queued. */
int cr_robot_send_layout_to(cr_robot *robot, uint8_t dst, uint8_t type, const cr_layout *layout, const void *payload_struct);
/* The same to report_destination (Errors, data reports, laser fragments). */
void cr_robot_send_layout(cr_robot *robot, uint8_t type, const cr_layout *layout, const void *payload_struct);
/* Cancels the current velocity command (bumper contact, mode change). */
void cr_robot_cancel_velocity(cr_robot *robot);
/* Module settings as loaded or defaulted: reset timers and run the module's hook. */
void cr_robot_settings_changed(cr_robot *robot, uint8_t module);
void cr_robot_load_defaults(cr_robot *robot, uint8_t module);
float cr_robot_tick_seconds(const cr_robot *robot);

#ifdef __cplusplus
}
#endif
#endif
