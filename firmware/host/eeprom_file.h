/* Emulated EEPROM for the host: an in-memory image, optionally backed by a file that
 * is replaced atomically (temporary file + rename) on every write. */
#ifndef EEPROM_FILE_H
#define EEPROM_FILE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_EEPROM_BYTES 1024u
#define SIM_EEPROM_PATH_MAX 1024u

typedef struct sim_eeprom {
  uint8_t image[SIM_EEPROM_BYTES];
  char path[SIM_EEPROM_PATH_MAX]; /* empty: memory only */
} sim_eeprom;

/* Loads path (missing file = erased EEPROM, all 0xFF); path NULL or "" = memory only.
 * Returns 0, or -1 when the path is too long. */
int sim_eeprom_open(sim_eeprom *eeprom, const char *path);
int sim_eeprom_read(sim_eeprom *eeprom, uint16_t address, uint8_t *bytes, uint16_t n);
/* Returns 0 when the bytes are in memory and, with a file, safely on disk. */
int sim_eeprom_write(sim_eeprom *eeprom, uint16_t address, const uint8_t *bytes, uint16_t n);

#ifdef __cplusplus
}
#endif
#endif
