/* cairn-robot: the Cairn firmware on simulated hardware, in real time or on a shared simulated clock. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "options.h"
#include "link_delay.h"
#include "sim_clock.h"
#include "transport.h"
#include "world_robot.h"

/* Set by the signal handler; the only mutable global, as a handler needs one. */
static volatile sig_atomic_t stop_requested = 0;

static void on_stop_signal(int signal_number) {
  (void)signal_number;
  stop_requested = 1;
}

static void install_signals(void) {
  struct sigaction action;
  memset(&action, 0, sizeof action);
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, NULL);
  sigaction(SIGTERM, &action, NULL);
  action.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &action, NULL);
}

/* mkdir -p of the directory part of path. */
static int make_parent_directories(const char *path) {
  char buffer[OPTIONS_PATH_MAX];
  char *p;
  snprintf(buffer, sizeof buffer, "%s", path);
  for (p = buffer + 1; *p; ++p) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buffer, 0755) != 0 && errno != EEXIST) return -1;
    *p = '/';
  }
  return 0;
}

/* What cr_eeprom_load found wrong (cr_eeprom_fault). */
static const char *eeprom_fault_text(int fault) {
  switch (fault) {
    case CR_EEPROM_FAULT_MAGIC: return "bad magic";
    case CR_EEPROM_FAULT_VERSION: return "another layout version";
    case CR_EEPROM_FAULT_CRC: return "bad length or CRC";
    case CR_EEPROM_FAULT_VALUE: return "a value out of range";
    case CR_EEPROM_FAULT_READ: return "read failed";
    default: return "unknown fault";
  }
}

static size_t write_to_link(void *context, const uint8_t *bytes, size_t n) {
  return link_delay_write((link_delay *)context, bytes, n);
}

static void add_ms(struct timespec *t, long ms) {
  t->tv_nsec += ms * 1000000L;
  while (t->tv_nsec >= 1000000000L) {
    t->tv_nsec -= 1000000000L;
    t->tv_sec++;
  }
}

/* One ground-truth line: Unix time, firmware time, the true pose. The Unix time lets a
 * console match the poses with what it received; the firmware time orders them. On a
 * shared clock the Unix time is the clock's (its origin plus the simulated time). */
static void write_truth(FILE *file, const cr_world_robot *robot, unsigned long device_ms, const sim_clock *clock) {
  struct timespec wall;
  double x, y, theta, unix_s;
  if (clock->shared) {
    unix_s = (double)sim_clock_origin_unix_ms(clock) * 1e-3 + (double)sim_clock_now_ns(clock) * 1e-9;
  } else {
    clock_gettime(CLOCK_REALTIME, &wall);
    unix_s = (double)wall.tv_sec + (double)wall.tv_nsec * 1e-9;
  }
  cr_world_robot_pose(robot, &x, &y, &theta);
  fprintf(file, "%.3f %.3f %.4f %.4f %.5f\n", unix_s, (double)device_ms * 1e-3, x, y, theta);
  fflush(file);
}

static double seconds_between(const struct timespec *a, const struct timespec *b) {
  return (double)(b->tv_sec - a->tv_sec) + (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

/* The room cairn-robot drives in without --world, a core/sim world file: the source
 * tree's resources/maps for a build tree, the installed share/cairn/maps, or
 * ../share/cairn/maps beside the executable. Returns 0 with the path, or -1 with a
 * reason naming the places looked at. */
static int find_room_world(char *path, size_t size, char *error, size_t error_size) {
  static const char room[] = "room.xml";
  char exe[OPTIONS_PATH_MAX];
  char beside[OPTIONS_PATH_MAX + 32] = "";
  const char *candidates[3];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  int count = 0;
  int i;
#ifdef CAIRN_ROBOT_MAPS_SOURCE_DIR
  candidates[count++] = CAIRN_ROBOT_MAPS_SOURCE_DIR;
#endif
#ifdef CAIRN_ROBOT_MAPS_INSTALL_DIR
  candidates[count++] = CAIRN_ROBOT_MAPS_INSTALL_DIR;
#endif
  if (n > 0) {
    char *slash;
    exe[n] = '\0';
    slash = strrchr(exe, '/');
    if (slash) {
      *slash = '\0';
      snprintf(beside, sizeof beside, "%s/../share/cairn/maps", exe);
      candidates[count++] = beside;
    }
  }
  for (i = 0; i < count; ++i) {
    snprintf(path, size, "%s/%s", candidates[i], room);
    if (access(path, R_OK) == 0) return 0;
  }
  snprintf(error, error_size, "the room's world file %s is missing (looked in %s%s%s%s%s); give --world FILE", room,
           count > 0 ? candidates[0] : "", count > 1 ? ", " : "", count > 1 ? candidates[1] : "", count > 2 ? ", " : "",
           count > 2 ? candidates[2] : "");
  return -1;
}

int main(int argc, char **argv) {
  robot_options options;
  char error[512];
  transport link;
  sim_config config;
  char room_path[OPTIONS_PATH_MAX + 64];
  cr_world_robot *robot;
  cr_robot *firmware;
  struct timespec deadline, now;
  uint8_t buffer[512];
  FILE *truth = NULL;          /* --truth */
  unsigned long device_ms = 0; /* firmware time, for the truth lines */
  unsigned long next_truth_ms = 0;
  sim_clock clock = {NULL, -1}; /* --clock */
  link_delay delay;             /* --link-delay: between the firmware and the link */
  int64_t tick_at_ns = 0;       /* on the clock: the simulated time of the next tick */

  if (options_parse(&options, argc, argv, error, sizeof error) != 0) {
    fprintf(stderr, "cairn-robot: %s\nTry 'cairn-robot --help'.\n", error);
    return 2;
  }
  if (options.help) {
    options_usage(stdout);
    return 0;
  }
  install_signals();
  /* Only the default place is ours to create; a given path is used as it is. */
  if (!options.eeprom_given && make_parent_directories(options.eeprom_path) != 0) {
    fprintf(stderr, "cairn-robot: cannot create the directory of %s: %s\n", options.eeprom_path, strerror(errno));
    return 1;
  }
  /* Checked before the link opens, so a refused file ends the robot before any console sees it. */
  if (sim_eeprom_check(options.eeprom_path, error, sizeof error) != 0) {
    fprintf(stderr, "cairn-robot: %s\n", error);
    return 1;
  }
  if (transport_open(&link, &options, error, sizeof error) != 0) {
    fprintf(stderr, "cairn-robot: %s\n", error);
    return 1;
  }
  if (options.transport == TRANSPORT_PTY) {
    printf("PTY %s\n", link.slave_path);
    fflush(stdout);
  }

  sim_config_defaults(&config);
  config.seed = options.seed;
  config.left_wheel_error = options.wheel_error;
  config.right_wheel_error = -options.wheel_error;
  for (int i = 0; i < 3; ++i) { /* yaw: degrees on the command line, radians in the simulator */
    const double scale = i == 2 ? 3.14159265358979323846 / 180.0 : 1.0;
    config.laser_mount[i] = options.laser_mount[i] * scale;
    config.depth_mount[i] = options.depth_mount[i] * scale;
    config.landmark_mount[i] = options.landmark_mount[i] * scale;
  }
  config.sensors = options.sensors;
  config.clock_drift_ppm = options.clock_drift_ppm;
  if (options.vision_given) {
    config.vision_rate_hz = options.vision[0];
    config.vision_latency_s = options.vision[1];
    config.vision_sigma_deg = options.vision[2];
    config.vision_bound_deg = options.vision[3];
    config.vision_dropout = options.vision[4];
  }
  link_delay_init(&delay, &link, options.link_latency_ms, options.link_jitter_ms, options.seed);
  if (!options.world_path) {
    if (find_room_world(room_path, sizeof room_path, error, sizeof error) != 0) {
      fprintf(stderr, "cairn-robot: %s\n", error);
      transport_close(&link);
      return 1;
    }
    options.world_path = room_path;
    if (!options.pose_given) {
      /* The room's centre, facing +x (a world's default is a free spot near its centre). */
      options.pose_given = 1;
      options.pose[0] = options.pose[1] = options.pose[2] = 0.0;
    }
  }
  robot = cr_world_robot_create(options.world_path, options.landmarks_path, options.pose_given ? options.pose : NULL, &config,
                                (uint8_t)options.id, options.eeprom_path, write_to_link, &delay, error, sizeof error);
  if (!robot) {
    fprintf(stderr, "cairn-robot: %s\n", error);
    transport_close(&link);
    return 1;
  }
  firmware = cr_world_robot_firmware(robot);
  if (options.truth_path) {
    if (make_parent_directories(options.truth_path) != 0 || !(truth = fopen(options.truth_path, "w"))) {
      fprintf(stderr, "cairn-robot: cannot write the ground truth to %s: %s\n", options.truth_path, strerror(errno));
      cr_world_robot_destroy(robot);
      transport_close(&link);
      return 1;
    }
  }
  if (firmware->eeprom_status > 0)
    fprintf(stderr, "cairn-robot: %s was corrupt (%s); kept a copy as %s; defaults loaded and written\n", options.eeprom_path,
            eeprom_fault_text(firmware->eeprom_status),
            cr_world_robot_eeprom_copy(robot) ? cr_world_robot_eeprom_copy(robot) : "(none)");

  if (options.clock_path[0]) {
    if (sim_clock_attach(&clock, options.clock_path, options.clock_slot, options.id, error, sizeof error) != 0) {
      fprintf(stderr, "cairn-robot: %s\n", error);
      if (truth) fclose(truth);
      cr_world_robot_destroy(robot);
      transport_close(&link);
      return 1;
    }
    tick_at_ns = sim_clock_now_ns(&clock);
  }

  /* Absolute deadlines: a slow tick delays the next one, but no drift accumulates. On a
   * clock the deadline is simulated time: the tick waits for the clock to reach it. */
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  while (!stop_requested) {
    size_t n;
    if (clock.shared) {
      const int reached = sim_clock_wait_until(&clock, tick_at_ns, 200);
      if (reached < 0) break;     /* the run is over */
      if (reached == 0) continue; /* look at stop_requested again */
    }
    while ((n = transport_read(&link, buffer, sizeof buffer)) > 0) {
      cr_world_robot_receive(robot, buffer, n);
      /* A datagram holds whole frames: what it leaves incomplete will never be completed. */
      if (link.kind == TRANSPORT_UDP) cr_robot_receive_end(firmware);
    }
    if (truth && device_ms >= next_truth_ms) {
      write_truth(truth, robot, device_ms, &clock);
      next_truth_ms += 100;
    }
    device_ms += cr_world_robot_tick_ms(robot);
    link_delay_advance(&delay, device_ms); /* what is due goes out before this tick's reports */
    cr_world_robot_step(robot);

    if (clock.shared) {
      tick_at_ns += (int64_t)cr_world_robot_tick_ms(robot) * 1000000;
      sim_clock_report(&clock, tick_at_ns);
      continue;
    }
    add_ms(&deadline, cr_world_robot_tick_ms(robot));
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (seconds_between(&deadline, &now) > 1.0) deadline = now; /* suspended or stalled: resynchronise instead of racing */
    while (!stop_requested && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, NULL) == EINTR) {}
  }
  sim_clock_close(&clock);
  link_delay_free(&delay);
  transport_close(&link);
  if (truth) fclose(truth);
  cr_world_robot_destroy(robot);
  return 0;
}
