/* Emulated EEPROM for the host: an in-memory image, optionally backed by a file that
 * is replaced atomically (temporary file + fsync + rename) on every write.
 *
 * The file is never taken for anything but an EEPROM image: an existing file backs the
 * EEPROM only when it is one (SIM_EEPROM_BYTES long and erased or starting with the
 * firmware's magic); anything else is refused and left untouched. A missing file is
 * created, but never its directory. */
#ifndef EEPROM_FILE_H
#define EEPROM_FILE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_EEPROM_BYTES 1024u
#define SIM_EEPROM_PATH_MAX 1024u

typedef struct sim_eeprom {
  uint8_t image[SIM_EEPROM_BYTES];
  char path[SIM_EEPROM_PATH_MAX]; /* empty: memory only */
  int hold;                       /* writes stay in memory until sim_eeprom_release */
  int dirty;                      /* a held write waits for the file */
} sim_eeprom;

/* Whether path may back the EEPROM: a missing file in an existing directory, or an
 * existing EEPROM image. Returns 0, or -1 with a reason naming the file in error. */
int sim_eeprom_check(const char *path, char *error, size_t error_size);
/* Loads path (missing file = erased EEPROM, all 0xFF); path NULL or "" = memory only.
 * Returns 0, or -1 with a reason (sim_eeprom_check, a path too long, a read error). */
int sim_eeprom_open(sim_eeprom *eeprom, const char *path, char *error, size_t error_size);
int sim_eeprom_read(sim_eeprom *eeprom, uint16_t address, uint8_t *bytes, uint16_t n);
/* Returns 0 when the bytes are in memory and, with a file, safely on disk. */
int sim_eeprom_write(sim_eeprom *eeprom, uint16_t address, const uint8_t *bytes, uint16_t n);
/* Ends hold and writes a held image to the file; 0 on success, -1 with a reason. */
int sim_eeprom_release(sim_eeprom *eeprom, char *error, size_t error_size);
/* Copies the file as it is on disk to the first free name of path.corrupt,
 * path.corrupt.2, ... (never replacing a file). Returns 0 with the copy's name, or -1
 * with a reason in copy_path. */
int sim_eeprom_keep_copy(const sim_eeprom *eeprom, char *copy_path, size_t copy_path_size);

#ifdef __cplusplus
}
#endif
#endif
