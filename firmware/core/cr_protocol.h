/* Numbers of the Cairn wire protocol (docs/protocol.md). */
#ifndef CR_PROTOCOL_H
#define CR_PROTOCOL_H

#define CR_HEADER_REPORT 0x2Au
#define CR_HEADER_COMMAND 0x23u
#define CR_BROADCAST_ID 0u
#define CR_MAX_PAYLOAD 253u
#define CR_FRAME_OVERHEAD 7u /* header 2, dst, size, src, type, checksum */
#define CR_MAX_FRAME (CR_MAX_PAYLOAD + CR_FRAME_OVERHEAD)

/* Report types. */
#define CR_PT_BOOT_UP 0x01u
#define CR_PT_ACK 0x02u
#define CR_PT_ERROR 0x03u
#define CR_PT_MODULE_SETTINGS_BASE 0x10u
#define CR_PT_MODULE_DATA_BASE 0x30u
/* Command types. */
#define CR_PT_DEFAULT_MODULE_SETTINGS 0x50u
#define CR_PT_GET_MODULE_SETTINGS 0x51u
#define CR_PT_GET_MODULE_DATA 0x52u
#define CR_PT_VELOCITY 0x53u
#define CR_PT_MODE 0x54u
#define CR_PT_WAYPOINTS 0x55u
#define CR_PT_UPDATE_SETTINGS_BASE 0x70u

/* Module IDs, in the order of resources/protocol/cairn-robot.json. */
enum cr_module_id {
  CR_MOD_ALL = 0, /* in Default/Get commands: every fitted module */
  CR_MOD_COMMUNICATION = 1,
  CR_MOD_DEAD_RECKONING,
  CR_MOD_MOTOR_DRIVER,
  CR_MOD_VELOCITY_PID,
  CR_MOD_ULTRASONIC,
  CR_MOD_COMPASS,
  CR_MOD_INFRARED,
  CR_MOD_BUMPERS,
  CR_MOD_IMU,
  CR_MOD_BATTERY,
  CR_MOD_WAYPOINT_NAVIGATION,
  CR_MOD_OBSTACLE_AVOIDANCE,
  CR_MOD_GPS,
  CR_MOD_LASER,
  CR_MOD_DEPTH_CAMERA,
  CR_MOD_RANGE_BEARING,
  CR_MOD_VISION_HEADING,
  CR_MODULE_COUNT = CR_MOD_VISION_HEADING
};

enum cr_ack_status {
  CR_ACK_OK = 0,
  CR_ACK_UNKNOWN_COMMAND = 1,
  CR_ACK_BAD_PAYLOAD = 2,
  CR_ACK_NO_SUCH_MODULE = 3,
  CR_ACK_OUT_OF_RANGE = 4,
  CR_ACK_STORAGE_FAILED = 5
};

enum cr_error_code {
  CR_ERR_POLL_FAILED = 1,
  CR_ERR_QUEUE_OVERFLOW = 2,
  CR_ERR_EEPROM_CORRUPT = 3,
  CR_ERR_LOW_BATTERY = 4,
  CR_ERR_BUMPER_CONTACT = 5
};

/* Detail of an eeprom_corrupt Error report. */
enum cr_eeprom_fault {
  CR_EEPROM_FAULT_MAGIC = 1,
  CR_EEPROM_FAULT_VERSION = 2,
  CR_EEPROM_FAULT_CRC = 3,
  CR_EEPROM_FAULT_VALUE = 4,
  CR_EEPROM_FAULT_READ = 5
};

enum cr_control_mode { CR_MODE_MANUAL = 0, CR_MODE_SEMI_AUTONOMOUS = 1, CR_MODE_AUTONOMOUS = 2 };

#endif
