#include "cr_eeprom.h"

#include <string.h>

#include "cr_robot.h"
#include "cr_wire.h"

uint16_t cr_crc16_ccitt(const uint8_t *bytes, uint16_t n, uint16_t crc) {
  uint16_t i;
  uint8_t bit;
  for (i = 0; i < n; ++i) {
    crc = (uint16_t)(crc ^ (uint16_t)((uint16_t)bytes[i] << 8));
    for (bit = 0; bit < 8; ++bit) crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
  }
  return crc;
}

static void *settings_of(cr_robot *robot, const cr_module_info *info) { return (uint8_t *)robot + info->settings_offset; }

int cr_eeprom_store(cr_robot *robot) {
  uint8_t image[CR_EEPROM_IMAGE_MAX];
  cr_writer w;
  uint8_t m;
  uint16_t crc;
  cr_writer_init(&w, image, (uint16_t)(sizeof image - 2u));
  cr_put_u32(&w, CR_EEPROM_MAGIC);
  cr_put_u16(&w, CR_EEPROM_LAYOUT_VERSION);
  cr_put_u16(&w, 0); /* body length, patched below */
  cr_put_u16(&w, robot->boot_count);
  for (m = 1; m <= CR_MODULE_COUNT; ++m) {
    const cr_module_info *info = cr_module_find(m);
    cr_layout_encode(&cr_general_settings_layout, &robot->general[m], &w);
    cr_layout_encode(info->settings_layout, settings_of(robot, info), &w);
  }
  if (w.overflow) return -1;
  /* The length counts every byte after the length field, the CRC included. */
  image[6] = (uint8_t)((w.length - 6u) & 0xFFu);
  image[7] = (uint8_t)((w.length - 6u) >> 8);
  crc = cr_crc16_ccitt(image, w.length, 0xFFFFu);
  image[w.length] = (uint8_t)(crc & 0xFFu);
  image[w.length + 1u] = (uint8_t)(crc >> 8);
  return robot->hal.eeprom_write(robot->hal.user, 0, image, (uint16_t)(w.length + 2u));
}

static int all_erased(const uint8_t *bytes, uint16_t n) {
  uint16_t i;
  for (i = 0; i < n; ++i)
    if (bytes[i] != 0xFFu) return 0;
  return 1;
}

int cr_eeprom_load(cr_robot *robot) {
  uint8_t image[CR_EEPROM_IMAGE_MAX];
  /* Decoded into scratch copies first: a bad value must leave the robot untouched. */
  cr_general_settings general[CR_MODULE_COUNT + 1];
  uint32_t specific_words[CR_EEPROM_IMAGE_MAX / 4u]; /* aligned for the settings structs */
  uint8_t *specific = (uint8_t *)specific_words;
  uint16_t specific_used = 0;
  cr_reader r;
  uint16_t body_length, boot_count, stored_crc;
  uint8_t m;

  if (robot->hal.eeprom_read(robot->hal.user, 0, image, CR_EEPROM_HEADER_BYTES) != 0) return CR_EEPROM_FAULT_READ;
  if (all_erased(image, CR_EEPROM_HEADER_BYTES)) return -1;
  cr_reader_init(&r, image, CR_EEPROM_HEADER_BYTES);
  if (cr_get_u32(&r) != CR_EEPROM_MAGIC) return CR_EEPROM_FAULT_MAGIC;
  if (cr_get_u16(&r) != CR_EEPROM_LAYOUT_VERSION) return CR_EEPROM_FAULT_VERSION;
  body_length = cr_get_u16(&r);
  if (body_length < 4u || body_length > CR_EEPROM_IMAGE_MAX - (CR_EEPROM_HEADER_BYTES - 2u)) return CR_EEPROM_FAULT_CRC;
  if (robot->hal.eeprom_read(robot->hal.user, CR_EEPROM_HEADER_BYTES, image + CR_EEPROM_HEADER_BYTES,
                             (uint16_t)(body_length - 2u)) != 0)
    return CR_EEPROM_FAULT_READ;
  {
    uint16_t total = (uint16_t)(CR_EEPROM_HEADER_BYTES - 2u + body_length);
    stored_crc = (uint16_t)(image[total - 2u] | (uint16_t)(image[total - 1u] << 8));
    if (cr_crc16_ccitt(image, (uint16_t)(total - 2u), 0xFFFFu) != stored_crc) return CR_EEPROM_FAULT_CRC;
    cr_reader_init(&r, image, (uint16_t)(total - 2u));
  }
  r.position = 8;
  boot_count = cr_get_u16(&r);
  for (m = 1; m <= CR_MODULE_COUNT; ++m) {
    const cr_module_info *info = cr_module_find(m);
    if (cr_layout_decode(&cr_general_settings_layout, &r, &general[m]) != CR_DECODE_OK) return CR_EEPROM_FAULT_VALUE;
    if (cr_layout_decode(info->settings_layout, &r, specific + specific_used) != CR_DECODE_OK) return CR_EEPROM_FAULT_VALUE;
    if (info->check_settings && !info->check_settings(robot, specific + specific_used)) return CR_EEPROM_FAULT_VALUE;
    specific_used = (uint16_t)(specific_used + ((info->settings_size + 3u) & ~3u));
  }
  if (cr_reader_remaining(&r) != 0) return CR_EEPROM_FAULT_VALUE;

  robot->boot_count = boot_count;
  specific_used = 0;
  for (m = 1; m <= CR_MODULE_COUNT; ++m) {
    const cr_module_info *info = cr_module_find(m);
    robot->general[m] = general[m];
    memcpy(settings_of(robot, info), specific + specific_used, info->settings_size);
    specific_used = (uint16_t)(specific_used + ((info->settings_size + 3u) & ~3u));
  }
  return 0;
}
