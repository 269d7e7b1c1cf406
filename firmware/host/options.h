/* Command line of cairn-robot. */
#ifndef OPTIONS_H
#define OPTIONS_H

#include <stdint.h>
#include <stdio.h>

typedef enum transport_kind { TRANSPORT_NONE, TRANSPORT_PTY, TRANSPORT_SERIAL, TRANSPORT_UDP, TRANSPORT_TCP } transport_kind;

#define OPTIONS_PATH_MAX 1024

typedef struct robot_options {
  int id;
  transport_kind transport;
  const char *pty_link;      /* --pty-link */
  const char *serial_device; /* --serial */
  long baud;
  char udp_host[256]; /* --udp HOST:PORT */
  int udp_port;
  int listen_port; /* --listen, 0 = any */
  int tcp_port;    /* --tcp-listen */
  char eeprom_path[OPTIONS_PATH_MAX];
  uint64_t seed;
  double wheel_error;
  unsigned link_latency_ms, link_jitter_ms; /* --link-delay MS[,JITTER] */
  double clock_drift_ppm;                   /* --clock-drift: the firmware clock runs this fast */
  double laser_mount[3];                    /* --laser-mount: x, y (m), yaw (deg) of the laser on the robot */
  double depth_mount[3];                    /* --depth-mount: the same for the depth camera */
  double landmark_mount[3];                 /* --landmark-mount: the same for the landmark reader */
  const char *world_path;                   /* --world: a core/sim world file; NULL = the 8 m x 6 m room */
  int pose_given;                           /* --pose X,Y,THETA */
  double pose[3];
  const char *truth_path;     /* --truth: ground-truth poses written here (with --world) */
  const char *landmarks_path; /* --landmarks: "ID X Y" lines (with --world) */
  unsigned sensors;           /* --sensors: SIM_SENSOR_* bits (sensor_set.h) */
  int vision_given;           /* --vision HZ,LATENCY,SIGMA,BOUND,DROPOUT */
  double vision[5];
  char clock_path[OPTIONS_PATH_MAX]; /* --clock FILE:SLOT: simulated time from a clock file (sim_clock.h); empty = real time */
  int clock_slot;
  int help;
  /* Which defaults an option replaced (for the checks across options). */
  int seed_given, baud_given, sensors_given, eeprom_given;
} robot_options;

/* Returns 0, or -1 with a one-line reason in error. */
int options_parse(robot_options *options, int argc, char **argv, char *error, size_t error_size);
void options_usage(FILE *out);

#endif
