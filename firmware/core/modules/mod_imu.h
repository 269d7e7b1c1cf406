/* Inertial measurement unit: accelerometer and gyroscope, clipped to their ranges. */
#ifndef MOD_IMU_H
#define MOD_IMU_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_imu_settings {
  uint16_t gyro_range_dps;
  uint8_t accel_range_g;
} cr_imu_settings;

typedef struct cr_imu_data {
  uint32_t time_ms;
  int16_t ax_mm_s2, ay_mm_s2, az_mm_s2;
  int16_t gx_mrad_s, gy_mrad_s, gz_mrad_s;
} cr_imu_data;

typedef struct cr_imu {
  cr_imu_settings settings;
  cr_imu_data data;
  cr_imu_sample sample;
  uint32_t sample_time_ms;
} cr_imu;

extern const cr_module_info cr_module_imu;

#ifdef __cplusplus
}
#endif
#endif
