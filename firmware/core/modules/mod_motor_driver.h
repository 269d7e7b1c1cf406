/* MD03 motor driver: applies the duty cycles the velocity controller asks for. */
#ifndef MOD_MOTOR_DRIVER_H
#define MOD_MOTOR_DRIVER_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_motor_driver_settings {
  uint8_t i2c_address;
  uint8_t acceleration;
  uint8_t max_duty_percent;
  uint8_t current_limit_dA;
} cr_motor_driver_settings;

typedef struct cr_motor_driver_data {
  int8_t left_duty_percent;
  int8_t right_duty_percent;
  uint8_t left_current_dA;
  uint8_t right_current_dA;
  uint8_t temperature_c;
} cr_motor_driver_data;

typedef struct cr_motor_driver {
  cr_motor_driver_settings settings;
  cr_motor_driver_data data;
  float requested_left, requested_right; /* duty in percent from the controller */
  int8_t applied_left, applied_right;
  cr_motor_status status;
} cr_motor_driver;

extern const cr_module_info cr_module_motor_driver;

void cr_motor_driver_request(struct cr_robot *robot, float left_percent, float right_percent);
/* Output phase: sends the requested (clamped) duty cycles to the board. */
void cr_motor_driver_apply(struct cr_robot *robot);

#ifdef __cplusplus
}
#endif
#endif
