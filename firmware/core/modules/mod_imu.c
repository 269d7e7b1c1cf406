#include "mod_imu.h"

#include "../cr_math.h"
#include "../cr_robot.h"

CR_FITTED_WITH(imu)

static const cr_imu_settings defaults = {250u, 2u};
static const cr_general_settings default_general = {1, 1, 1, 5};

#define STANDARD_GRAVITY 9.80665f
#define DEG_TO_RAD (CR_PI / 180.0f)

static void acquire(cr_robot *robot) {
  cr_imu *imu = &robot->imu;
  cr_imu_sample sample;
  if (!cr_robot_poll_result(robot, CR_MOD_IMU, robot->hal.imu(robot->hal.user, &sample), 0)) return;
  imu->sample = sample;
  imu->sample_time_ms = robot->hal.now_ms(robot->hal.user);
}

static int16_t clip(float value, float range, float to_wire) { return cr_round_i16(cr_clampf(value, -range, range) * to_wire); }

static void refresh_data(cr_robot *robot) {
  cr_imu *imu = &robot->imu;
  /* The sensor saturates at its configured range; the wire saturates at +-32.767. */
  float a = (float)imu->settings.accel_range_g * STANDARD_GRAVITY;
  float g = (float)imu->settings.gyro_range_dps * DEG_TO_RAD;
  imu->data.time_ms = imu->sample_time_ms;
  imu->data.ax_mm_s2 = clip(imu->sample.ax, a, 1e3f);
  imu->data.ay_mm_s2 = clip(imu->sample.ay, a, 1e3f);
  imu->data.az_mm_s2 = clip(imu->sample.az, a, 1e3f);
  imu->data.gx_mrad_s = clip(imu->sample.gx, g, 1e3f);
  imu->data.gy_mrad_s = clip(imu->sample.gy, g, 1e3f);
  imu->data.gz_mrad_s = clip(imu->sample.gz, g, 1e3f);
}

const cr_module_info cr_module_imu = {
    CR_MODULE_COMMON(CR_MOD_IMU, imu),
    .fitted = fitted,
    .acquire = acquire,
    .refresh_data = refresh_data,
};
