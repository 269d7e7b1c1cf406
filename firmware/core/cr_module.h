/* What every firmware module has in common: the four general settings and a
 * descriptor that the robot core walks in its phases. */
#ifndef CR_MODULE_H
#define CR_MODULE_H

#include <stdint.h>

#include "cr_hal.h"
#include "cr_layout.h"
#include "cr_layout_tables.h" /* generated from the layout file: cr_<module>_{settings,data}_layout */

#ifdef __cplusplus
extern "C" {
#endif

struct cr_robot;

typedef struct cr_general_settings {
  uint8_t enable;
  uint8_t scan_interval; /* ticks between acquisitions */
  uint8_t auto_report;
  uint8_t report_interval; /* ticks between periodic data reports */
} cr_general_settings;

extern const cr_layout cr_general_settings_layout;

typedef struct cr_module_info {
  uint8_t id;
  const char *name;                 /* snake_case, as in the layout file */
  const cr_layout *settings_layout; /* module-specific part; general settings precede it */
  const cr_layout *data_layout;
  uint16_t settings_offset; /* offsetof(cr_robot, <module>.settings) */
  uint16_t settings_size;
  uint16_t data_offset; /* offsetof(cr_robot, <module>.data) */
  const void *default_settings;
  const cr_general_settings *default_general;
  /* 1 when the board has the hardware; NULL = always (virtual modules). */
  int (*fitted)(const cr_hal *hal);
  /* Input phase, every scan_interval ticks while enabled. */
  void (*acquire)(struct cr_robot *robot);
  /* Fills the data struct from the module state just before a data report. */
  void (*refresh_data)(struct cr_robot *robot);
  /* Periodic reports only when this returns 1 (a sensor with its own frame rate: a report
   * per new frame, none for a dropped one); the report goes out at the first tick it does
   * once report_interval has passed. NULL = every report_interval. */
  int (*report_due)(const struct cr_robot *robot);
  /* Sends the data report itself instead of the generic single packet (laser). */
  void (*send_data)(struct cr_robot *robot);
  /* Output phase, every tick while fitted and enabled, after the periodic reports: a
   * report too large for the queue sends its next part (depth camera). NULL = none. */
  void (*flush)(struct cr_robot *robot);
  /* Rules across fields that a per-field range cannot say; 1 = acceptable. */
  int (*check_settings)(const struct cr_robot *robot, const void *settings);
  /* Runs after the settings changed (update, default, EEPROM load). */
  void (*settings_changed)(struct cr_robot *robot);
} cr_module_info;

/* What every module file states alike, said once here. In a module file, after its
 * `defaults` and `default_general`:
 *   CR_FITTED_WITH(battery)            fitted(): the board has HAL hook hal->battery
 *   const cr_module_info cr_module_battery = {
 *       CR_MODULE_COMMON(CR_MOD_BATTERY, battery), ...its hooks };
 * where `battery` is the module's member of cr_robot and its name on the wire. The
 * layouts cr_battery_settings_layout and cr_battery_data_layout are generated from
 * resources/protocol/cairn-robot.json (firmware/tools/layout_tables.py). */
#define CR_FITTED_WITH(hook) \
  static int fitted(const cr_hal *hal) { return hal->hook != NULL; }
#define CR_MODULE_COMMON(module_id, member)                                                                                \
  .id = module_id, .name = #member, .settings_layout = &cr_##member##_settings_layout,                                     \
  .data_layout = &cr_##member##_data_layout, .settings_offset = offsetof(struct cr_robot, member.settings),                \
  .settings_size = sizeof(((struct cr_robot *)0)->member.settings), .data_offset = offsetof(struct cr_robot, member.data), \
  .default_settings = &defaults, .default_general = &default_general

/* The descriptor of module id (1..CR_MODULE_COUNT), NULL for any other id. */
const cr_module_info *cr_module_find(uint8_t id);

#ifdef __cplusplus
}
#endif
#endif
