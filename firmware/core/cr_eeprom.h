/* EEPROM image of the settings: magic, layout version, length, boot_count, every
 * module's settings in wire format (general part first), CRC-16/CCITT over it all. */
#ifndef CR_EEPROM_H
#define CR_EEPROM_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CR_EEPROM_MAGIC 0x454E5243ul /* "CRNE" little-endian */
#define CR_EEPROM_LAYOUT_VERSION 4u  /* 2: the depth camera module (15); 3: range_bearing (16); 4: vision_heading (17) */
#define CR_EEPROM_HEADER_BYTES 10u
#define CR_EEPROM_IMAGE_MAX 256u /* bytes the HAL's storage must offer */

struct cr_robot;

uint16_t cr_crc16_ccitt(const uint8_t *bytes, uint16_t n, uint16_t crc);

/* Loads settings and boot_count into robot. Returns 0 when loaded, -1 when the EEPROM
 * is blank (erased, all 0xFF), or a cr_eeprom_fault; the robot is untouched unless 0. */
int cr_eeprom_load(struct cr_robot *robot);
/* Writes the robot's settings and boot_count; returns 0 on success. */
int cr_eeprom_store(struct cr_robot *robot);

#ifdef __cplusplus
}
#endif
#endif
