#include "eeprom_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cr_eeprom.h"

static int fail(char *error, size_t size, const char *format, const char *a, const char *b) {
  if (error && size) snprintf(error, size, format, a, b);
  return -1;
}

/* The directory part of path ("." for a bare name). */
static void directory_of(const char *path, char *out, size_t size) {
  const char *slash = strrchr(path, '/');
  if (!slash)
    snprintf(out, size, ".");
  else if (slash == path)
    snprintf(out, size, "/");
  else
    snprintf(out, size, "%.*s", (int)(slash - path), path);
}

static int read_whole(const char *path, uint8_t *bytes, size_t n) {
  size_t got = 0;
  int fd;
  errno = 0;
  fd = open(path, O_RDONLY);
  if (fd < 0) return -1;
  while (got < n) {
    ssize_t r = read(fd, bytes + got, n - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += (size_t)r;
  }
  close(fd);
  return got == n ? 0 : -1;
}

/* The image is erased (a fresh chip) or carries cr_eeprom.c's magic; its version, CRC
 * and values are the firmware's to judge (a corrupt image is reported, and kept). */
static int is_image(const uint8_t *image) {
  static const uint8_t magic[4] = {(uint8_t)(CR_EEPROM_MAGIC & 0xFFu), (uint8_t)((CR_EEPROM_MAGIC >> 8) & 0xFFu),
                                   (uint8_t)((CR_EEPROM_MAGIC >> 16) & 0xFFu), (uint8_t)(CR_EEPROM_MAGIC >> 24)};
  size_t i;
  if (memcmp(image, magic, sizeof magic) == 0) return 1;
  for (i = 0; i < SIM_EEPROM_BYTES; ++i)
    if (image[i] != 0xFFu) return 0;
  return 1;
}

static int check(const char *path, uint8_t *image, int *exists, char *error, size_t size) {
  struct stat st;
  uint8_t scratch[SIM_EEPROM_BYTES];
  char directory[SIM_EEPROM_PATH_MAX];
  char bytes[32];
  *exists = 0;
  if (!image) image = scratch;
  if (stat(path, &st) != 0) {
    if (errno != ENOENT) return fail(error, size, "cannot use %s as the EEPROM: %s", path, strerror(errno));
    /* A missing file is created, its directory is not: a mistyped path must not grow a tree. */
    directory_of(path, directory, sizeof directory);
    if (stat(directory, &st) != 0) return fail(error, size, "directory %s does not exist (for the EEPROM %s)", directory, path);
    if (!S_ISDIR(st.st_mode)) return fail(error, size, "%s is not a directory (for the EEPROM %s)", directory, path);
    return 0;
  }
  *exists = 1;
  if (S_ISDIR(st.st_mode)) return fail(error, size, "%s is a directory, not an EEPROM image%s", path, "");
  if (!S_ISREG(st.st_mode)) return fail(error, size, "%s is not a regular file, not an EEPROM image%s", path, "");
  if (st.st_size != (off_t)SIM_EEPROM_BYTES) {
    snprintf(bytes, sizeof bytes, "%lld", (long long)st.st_size);
    return fail(error, size, "%s is not a Cairn EEPROM image (%s bytes, an image has 1024); left untouched", path, bytes);
  }
  if (read_whole(path, image, SIM_EEPROM_BYTES) != 0)
    return fail(error, size, "cannot read the EEPROM %s: %s", path, errno ? strerror(errno) : "short read");
  if (!is_image(image))
    return fail(error, size, "%s is not a Cairn EEPROM image (no \"CRNE\" magic at its start); left untouched%s", path, "");
  return 0;
}

int sim_eeprom_check(const char *path, char *error, size_t error_size) {
  int exists;
  return check(path, NULL, &exists, error, error_size);
}

int sim_eeprom_open(sim_eeprom *eeprom, const char *path, char *error, size_t error_size) {
  int exists;
  memset(eeprom->image, 0xFF, sizeof eeprom->image);
  eeprom->path[0] = '\0';
  eeprom->hold = 0;
  eeprom->dirty = 0;
  if (!path || !*path) return 0;
  /* Room for the ".tmp" and ".corrupt.NN" names beside it. */
  if (strlen(path) + 16 >= sizeof eeprom->path) return fail(error, error_size, "the EEPROM path %s is too long%s", path, "");
  if (check(path, eeprom->image, &exists, error, error_size) != 0) {
    memset(eeprom->image, 0xFF, sizeof eeprom->image);
    return -1;
  }
  strcpy(eeprom->path, path);
  return 0;
}

int sim_eeprom_read(sim_eeprom *eeprom, uint16_t address, uint8_t *bytes, uint16_t n) {
  if ((uint32_t)address + n > SIM_EEPROM_BYTES) return -1;
  memcpy(bytes, eeprom->image + address, n);
  return 0;
}

/* Writes all of bytes to a new file name (O_EXCL: never through an existing file) and
 * syncs it. */
static int write_new_file(const char *name, const uint8_t *bytes, size_t n) {
  size_t done = 0;
  int ok;
  int fd = open(name, O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return -1;
  while (done < n) {
    ssize_t w = write(fd, bytes + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;
    done += (size_t)w;
  }
  ok = done == n && fsync(fd) == 0;
  ok = close(fd) == 0 && ok;
  if (!ok) {
    int saved = errno;
    unlink(name); /* ours (O_EXCL): no half-written file stays behind */
    errno = saved;
    return -1;
  }
  return 0;
}

static void sync_directory(const char *path) {
  char directory[SIM_EEPROM_PATH_MAX];
  int fd;
  directory_of(path, directory, sizeof directory);
  fd = open(directory, O_RDONLY);
  if (fd < 0) return;
  fsync(fd); /* the rename itself reaches the disk */
  close(fd);
}

static int persist(const sim_eeprom *eeprom) {
  char temporary[SIM_EEPROM_PATH_MAX + 8];
  snprintf(temporary, sizeof temporary, "%s.tmp", eeprom->path);
  unlink(temporary); /* a leftover of a crash */
  /* rename() replaces the old image in one step: a crash leaves old or new, never half. */
  if (write_new_file(temporary, eeprom->image, sizeof eeprom->image) != 0 || rename(temporary, eeprom->path) != 0) {
    int saved = errno;
    unlink(temporary);
    errno = saved;
    return -1;
  }
  sync_directory(eeprom->path);
  return 0;
}

int sim_eeprom_write(sim_eeprom *eeprom, uint16_t address, const uint8_t *bytes, uint16_t n) {
  if ((uint32_t)address + n > SIM_EEPROM_BYTES) return -1;
  memcpy(eeprom->image + address, bytes, n);
  if (!eeprom->path[0]) return 0;
  if (eeprom->hold) {
    eeprom->dirty = 1;
    return 0;
  }
  return persist(eeprom);
}

int sim_eeprom_release(sim_eeprom *eeprom, char *error, size_t error_size) {
  int was_dirty = eeprom->dirty;
  eeprom->hold = 0;
  eeprom->dirty = 0;
  if (!was_dirty || !eeprom->path[0] || persist(eeprom) == 0) return 0;
  return fail(error, error_size, "cannot write the EEPROM %s: %s", eeprom->path, strerror(errno));
}

int sim_eeprom_keep_copy(const sim_eeprom *eeprom, char *copy_path, size_t copy_path_size) {
  uint8_t original[SIM_EEPROM_BYTES];
  int n;
  if (!eeprom->path[0] || read_whole(eeprom->path, original, sizeof original) != 0)
    return fail(copy_path, copy_path_size, "cannot read %s to keep a copy: %s", eeprom->path,
                errno ? strerror(errno) : "short read");
  for (n = 1; n < 100; ++n) {
    if (n == 1)
      snprintf(copy_path, copy_path_size, "%s.corrupt", eeprom->path);
    else
      snprintf(copy_path, copy_path_size, "%s.corrupt.%d", eeprom->path, n);
    if (write_new_file(copy_path, original, sizeof original) == 0) return 0;
    if (errno != EEXIST) break;
    /* An earlier copy stays; try the next name. */
  }
  {
    char tried[SIM_EEPROM_PATH_MAX + 16];
    snprintf(tried, sizeof tried, "%s", copy_path);
    return fail(copy_path, copy_path_size, "cannot keep a copy of %s as %s", eeprom->path, tried);
  }
}
