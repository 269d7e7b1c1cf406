#include "mod_battery.h"

#include "../cr_math.h"
#include "../cr_robot.h"

CR_FITTED_WITH(battery)

/* A 12 V, 7 Ah lead-acid pack. */
static const cr_battery_settings defaults = {11000u, 7000u};
static const cr_general_settings default_general = {1, 50, 1, 250}; /* sample every second, report every 5 s */

/* Low-battery warnings re-arm only after the voltage recovers by this much. */
#define LOW_VOLTAGE_HYSTERESIS_V 0.2f
/* First estimate of the charge from the resting voltage: low_voltage is empty,
 * low_voltage * 1.15 full; coulomb counting takes over from there. */
#define FULL_OVER_LOW 1.15f

static void acquire(cr_robot *robot) {
  cr_battery *b = &robot->battery;
  cr_battery_sample sample;
  uint32_t now = robot->hal.now_ms(robot->hal.user);
  float low = (float)b->settings.low_voltage_mv * 1e-3f;
  if (!cr_robot_poll_result(robot, CR_MOD_BATTERY, robot->hal.battery(robot->hal.user, &sample), 0)) return;
  if (!b->has_sample) {
    float span = low * (FULL_OVER_LOW - 1.0f);
    b->charge_percent = span > 0.0f ? cr_clampf(100.0f * (sample.voltage_v - low) / span, 0.0f, 100.0f) : 100.0f;
    b->has_sample = 1;
  } else if (b->settings.capacity_mah > 0) {
    float hours = (float)(uint32_t)(now - b->last_sample_ms) / 3.6e6f;
    float used_mah = sample.current_a * 1e3f * hours;
    b->charge_percent = cr_clampf(b->charge_percent - 100.0f * used_mah / (float)b->settings.capacity_mah, 0.0f, 100.0f);
  }
  b->last_sample_ms = now;
  b->sample = sample;
  if (!b->low_reported && sample.voltage_v < low) {
    cr_robot_report_error(robot, CR_MOD_BATTERY, CR_ERR_LOW_BATTERY, cr_round_u16(sample.voltage_v * 1e3f));
    b->low_reported = 1;
  } else if (b->low_reported && sample.voltage_v > low + LOW_VOLTAGE_HYSTERESIS_V) {
    b->low_reported = 0;
  }
}

static void refresh_data(cr_robot *robot) {
  cr_battery *b = &robot->battery;
  b->data.voltage_mv = cr_round_u16(b->sample.voltage_v * 1e3f);
  b->data.current_ma = cr_round_i16(b->sample.current_a * 1e3f);
  b->data.charge_percent = cr_round_u8(b->charge_percent);
}

const cr_module_info cr_module_battery = {
    CR_MODULE_COMMON(CR_MOD_BATTERY, battery),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
};
