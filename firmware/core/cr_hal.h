/* Hardware abstraction layer: everything the firmware needs from the board, as
 * function pointers plus a user pointer passed back on every call. A sensor pointer
 * left NULL means the sensor is not fitted; its module is then absent from the
 * boot-up module_mask and commands to it answer no_such_module.
 * Functions returning int return 0 on success; anything else is a failed poll. */
#ifndef CR_HAL_H
#define CR_HAL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_motor_output {
  int8_t left_duty_percent; /* -100..100, sign = direction */
  int8_t right_duty_percent;
  uint8_t acceleration;     /* MD03 acceleration register, 0 fastest */
  uint8_t current_limit_dA; /* 0.1 A */
  uint8_t i2c_address;
} cr_motor_output;

typedef struct cr_motor_status {
  uint8_t left_current_dA;
  uint8_t right_current_dA;
  uint8_t temperature_c;
} cr_motor_status;

typedef struct cr_compass_sample {
  float heading_deg; /* magnetic heading, clockwise from north, 0..360 */
  float mx_ut, my_ut, mz_ut;
} cr_compass_sample;

typedef struct cr_imu_sample {
  float ax, ay, az; /* m/s^2 */
  float gx, gy, gz; /* rad/s */
} cr_imu_sample;

/* One absolute heading from vision (a camera with its own processor and frame rate: a
 * stereo rig against the mapped scene, a visual compass). The result is late: the frame
 * was taken at taken_ms, some processing time before the HAL hands it over. */
typedef struct cr_vision_heading_sample {
  uint8_t fresh;     /* 1: a frame finished since the last call; 0: none (the rest unset) */
  uint32_t taken_ms; /* now_ms() clock when the frame was taken */
  float heading_deg; /* clockwise from north, 0..360, as the compass sample */
} cr_vision_heading_sample;

typedef struct cr_battery_sample {
  float voltage_v;
  float current_a; /* positive while discharging */
} cr_battery_sample;

typedef struct cr_gps_sample {
  int32_t lat_e7, lon_e7; /* 1e-7 degree */
  int32_t alt_cm;
  uint8_t fix; /* 0 none, 1 2D, 2 3D */
  uint8_t satellites;
} cr_gps_sample;

typedef struct cr_laser_request {
  int16_t angle_min_cdeg; /* first beam, 0.01 degree, 0 = straight ahead, CCW positive */
  uint8_t angle_step_cdeg;
  uint16_t count;
  uint16_t max_range_mm;
} cr_laser_request;

/* One point of a depth cloud in the camera frame: x forward along the optical axis, y
 * left, z up, origin at the optical centre; millimetres (±32.7 m). */
typedef struct cr_depth_point {
  int16_t x_mm, y_mm, z_mm;
} cr_depth_point;

typedef struct cr_depth_request {
  uint8_t width, height;         /* points across and down the down-sampled image */
  uint16_t hfov_cdeg, vfov_cdeg; /* field of view, 0.01 degree */
  uint16_t max_range_mm;         /* pixels farther away count as no return */
} cr_depth_request;

/* What the range-bearing landmark sensor (RFID reader, barcode camera) is asked for. */
typedef struct cr_landmark_request {
  uint16_t max_range_mm; /* landmarks farther away are not reported */
  uint16_t fov_cdeg;     /* field of view centred on straight ahead, 0.01 degree; 36000 = all round */
  uint8_t capacity;      /* sightings the caller has room for */
} cr_landmark_request;

/* One landmark in view: the signature read off it and where it is in the robot frame. */
typedef struct cr_landmark_sighting {
  uint16_t barcode; /* tag or barcode read */
  uint16_t subject; /* landmark the barcode names, 0 = unknown */
  uint16_t range_mm;
  int16_t bearing_mrad; /* 0 = straight ahead, CCW positive, -pi..pi */
} cr_landmark_sighting;

typedef struct cr_hal {
  void *user;

  /* Milliseconds since an arbitrary start; wraps after 49 days. Required. */
  uint32_t (*now_ms)(void *user);
  /* Queues bytes on the link to the coordinator and returns how many it took; the
   * firmware keeps the rest and tries again next tick. Required. */
  size_t (*write)(void *user, const uint8_t *bytes, size_t n);
  /* Non-volatile storage of at least CR_EEPROM_IMAGE_MAX bytes. Required. */
  int (*eeprom_read)(void *user, uint16_t address, uint8_t *bytes, uint16_t n);
  int (*eeprom_write)(void *user, uint16_t address, const uint8_t *bytes, uint16_t n);

  /* MD03 motor driver. */
  int (*motor_output)(void *user, const cr_motor_output *out);
  int (*motor_status)(void *user, cr_motor_status *status);
  /* Cumulative wheel encoder counts (wrap freely). */
  int (*encoders)(void *user, int32_t *left, int32_t *right);

  /* Fires ultrasonic sensor `index` and returns the round-trip echo time, 0 = no echo
   * before max_echo_us. Sensor i of n looks at bearing 360*i/n degrees (0 = forward, CCW). */
  int (*ultrasonic_echo)(void *user, uint8_t index, uint16_t max_echo_us, uint16_t *echo_us);
  /* Infrared range in mm, 0 = nothing in range; same bearing convention. */
  int (*infrared_range)(void *user, uint8_t index, uint16_t *range_mm);
  /* Bit i set while bumper i is pressed. */
  int (*bumpers)(void *user, uint8_t *pressed);
  int (*compass)(void *user, cr_compass_sample *sample);
  int (*imu)(void *user, cr_imu_sample *sample);
  int (*battery)(void *user, cr_battery_sample *sample);
  int (*gps)(void *user, cr_gps_sample *sample);
  /* Fills ranges_mm[0..count) (0 = no return). */
  int (*laser_scan)(void *user, const cr_laser_request *request, uint16_t *ranges_mm);
  /* One down-sampled depth image as points: fills points[0..*count), at most
   * width * height, leaving out pixels without a return (nothing within max_range). */
  int (*depth_cloud)(void *user, const cr_depth_request *request, cr_depth_point *points, uint16_t *count);
  /* The landmarks in view now: fills sightings[0..*count), at most request->capacity
   * (the nearest first when more are in view). */
  int (*landmarks)(void *user, const cr_landmark_request *request, cr_landmark_sighting *sightings, uint8_t *count);
  /* The newest vision heading that finished since the last call (older ones finished
   * since then are skipped); sample->fresh = 0 when none did. No frame is not a failure. */
  int (*vision_heading)(void *user, cr_vision_heading_sample *sample);
} cr_hal;

#ifdef __cplusplus
}
#endif
#endif
