#include "eeprom_file.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

int sim_eeprom_open(sim_eeprom *eeprom, const char *path) {
  FILE *f;
  memset(eeprom->image, 0xFF, sizeof eeprom->image);
  eeprom->path[0] = '\0';
  if (!path || !*path) return 0;
  if (strlen(path) + 8 >= sizeof eeprom->path) return -1;
  strcpy(eeprom->path, path);
  f = fopen(path, "rb");
  if (f) {
    /* A short file reads as erased beyond its end, like a fresh chip. */
    size_t got = fread(eeprom->image, 1, sizeof eeprom->image, f);
    (void)got;
    fclose(f);
  }
  return 0;
}

int sim_eeprom_read(sim_eeprom *eeprom, uint16_t address, uint8_t *bytes, uint16_t n) {
  if ((uint32_t)address + n > SIM_EEPROM_BYTES) return -1;
  memcpy(bytes, eeprom->image + address, n);
  return 0;
}

static int persist(const sim_eeprom *eeprom) {
  char temporary[SIM_EEPROM_PATH_MAX + 8];
  FILE *f;
  int ok;
  snprintf(temporary, sizeof temporary, "%s.tmp", eeprom->path);
  f = fopen(temporary, "wb");
  if (!f) return -1;
  ok = fwrite(eeprom->image, 1, sizeof eeprom->image, f) == sizeof eeprom->image;
  ok = fflush(f) == 0 && ok;
  ok = fsync(fileno(f)) == 0 && ok;
  ok = fclose(f) == 0 && ok;
  /* rename() replaces the old image in one step: a crash leaves old or new, never half. */
  if (!ok || rename(temporary, eeprom->path) != 0) {
    remove(temporary);
    return -1;
  }
  return 0;
}

int sim_eeprom_write(sim_eeprom *eeprom, uint16_t address, const uint8_t *bytes, uint16_t n) {
  if ((uint32_t)address + n > SIM_EEPROM_BYTES) return -1;
  memcpy(eeprom->image + address, bytes, n);
  return eeprom->path[0] ? persist(eeprom) : 0;
}
