/* Bumpers: contact switches; a new contact is reported and can stop the robot. */
#ifndef MOD_BUMPERS_H
#define MOD_BUMPERS_H

#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_bumpers_settings {
  uint8_t sensor_count;
  uint8_t stop_on_contact;
} cr_bumpers_settings;

typedef struct cr_bumpers_data {
  uint8_t count;
  uint8_t pressed;
} cr_bumpers_data;

typedef struct cr_bumpers {
  cr_bumpers_settings settings;
  cr_bumpers_data data;
  uint8_t pressed;
  uint8_t holding; /* navigation paused while a stopping contact lasts */
} cr_bumpers;

extern const cr_module_info cr_module_bumpers;

#ifdef __cplusplus
}
#endif
#endif
