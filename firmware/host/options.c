#include "options.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sensor_set.h"
#include "sim_clock.h"

void options_usage(FILE *out) {
  fputs(
      "Usage: cairn-robot --id N TRANSPORT [options]\n"
      "Runs a virtual Cairn robot: the robot firmware on simulated hardware in an\n"
      "8 m x 6 m room (the Cairn simulator's world maps/room.xml) or another world of\n"
      "the simulator, in real time (or on a shared --clock), talking the Cairn packet\n"
      "protocol.\n"
      "\n"
      "Transport (exactly one):\n"
      "  --pty                 create a pseudo-terminal; prints \"PTY /dev/pts/N\"\n"
      "    --pty-link PATH     also make PATH a symlink to it (removed on exit)\n"
      "  --serial DEVICE       a serial port\n"
      "    --baud B            its baud rate (default 115200)\n"
      "  --udp HOST:PORT       send reports to HOST:PORT, take commands on the socket\n"
      "    --listen PORT       local UDP port (default: any)\n"
      "  --tcp-listen PORT     accept one console at a time on this TCP port\n"
      "\n"
      "Options:\n"
      "  --id N                robot ID, 1-255 (required)\n"
      "  --eeprom FILE         settings storage (default:\n"
      "                        $XDG_DATA_HOME/cairn/robot-N.eeprom or\n"
      "                        ~/.local/share/cairn/robot-N.eeprom); an existing\n"
      "                        FILE must be an EEPROM image, its directory must exist\n"
      "  --seed S              seed of the sensor noise (default: the ID)\n"
      "  --wheel-error E       systematic wheel diameter error, left +E right -E\n"
      "                        (default 0.002)\n"
      "  --link-delay MS[,JITTER]\n"
      "                        hold every report MS ms (± JITTER ms, uniform, seeded)\n"
      "                        before it goes out, in order, as a slow radio would\n"
      "                        (default 0: at once); up to 2000 ms\n"
      "  --clock-drift PPM     the firmware clock runs PPM parts per million fast\n"
      "                        (negative: slow), within ±1000 (default 0)\n"
      "  --laser-mount X,Y,YAW where the laser sits: metres ahead and left of the axle\n"
      "                        centre, degrees from the heading (default 0,0,0)\n"
      "  --depth-mount X,Y,YAW the same for the depth camera (its height stays 0.3 m)\n"
      "  --landmark-mount X,Y,YAW\n"
      "                        the same for the landmark (RFID) reader\n"
      "  --world FILE          drive in this world instead of the room: an occupancy\n"
      "                        grid (MAPINFO .xml, map_server .yaml), a line map\n"
      "                        (LINEMAP .xml) or a floor plan image at 2 cm/px\n"
      "  --pose X,Y,THETA      start pose in metres and radians (default: the room's\n"
      "                        centre, or a free spot near the world's centre)\n"
      "  --truth FILE          with --world: write the true pose (ground truth) ten\n"
      "                        times a second as lines \"WALL_S DEVICE_S X Y THETA\"\n"
      "                        (Unix time and firmware time in seconds, metres, radians)\n"
      "  --sensors LIST        the sensors the robot carries, comma-separated, from:\n"
      "                        laser, ultrasonic, infrared, bumpers, compass, imu,\n"
      "                        gps, battery, depth, landmarks, vision (default: all\n"
      "                        but depth and vision; depth and landmarks need\n"
      "                        --world). Left-out sensors' modules are absent.\n"
      "  --landmarks FILE      with --world: landmarks the range-bearing sensor sees,\n"
      "                        one \"ID X Y\" a line (world frame, metres)\n"
      "  --vision HZ,LATENCY,SIGMA,BOUND,DROPOUT\n"
      "                        the vision heading (sensor \"vision\"): frames a second,\n"
      "                        seconds from frame to result, error sigma and bound\n"
      "                        in degrees, share of frames without a result\n"
      "                        (default 5,0.2,0.3,1,0.05)\n"
      "  --clock FILE:SLOT     run on the simulated time of a clock file (made by\n"
      "                        `cairn run --speed`) instead of real time: wait for it\n"
      "                        before each tick and report each tick in slot SLOT;\n"
      "                        the truth lines are stamped with the clock's time\n"
      "  -h, --help            show this text\n"
      "\n"
      "Long options may be abbreviated to a unique prefix and take their value as\n"
      "--name VALUE or --name=VALUE. Bad usage exits with status 2.\n",
      out);
}

static int parse_long(const char *text, long lo, long hi, long *out) {
  char *end;
  long v;
  errno = 0;
  v = strtol(text, &end, 10);
  if (errno || end == text || *end || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

static int fail(char *error, size_t size, const char *what, const char *arg) {
  snprintf(error, size, "%s%s%s", what, arg ? ": " : "", arg ? arg : "");
  return -1;
}

static int set_transport(robot_options *o, transport_kind kind, char *error, size_t size) {
  if (o->transport != TRANSPORT_NONE) return fail(error, size, "give exactly one of --pty, --serial, --udp, --tcp-listen", NULL);
  o->transport = kind;
  return 0;
}

static int default_eeprom_path(robot_options *o, char *error, size_t size) {
  const char *data = getenv("XDG_DATA_HOME");
  const char *home = getenv("HOME");
  int n;
  if (data && *data)
    n = snprintf(o->eeprom_path, sizeof o->eeprom_path, "%s/cairn/robot-%d.eeprom", data, o->id);
  else if (home && *home)
    n = snprintf(o->eeprom_path, sizeof o->eeprom_path, "%s/.local/share/cairn/robot-%d.eeprom", home, o->id);
  else
    return fail(error, size, "neither XDG_DATA_HOME nor HOME is set; give --eeprom FILE", NULL);
  if (n < 0 || (size_t)n >= sizeof o->eeprom_path)
    return fail(error, size, "the default EEPROM path is too long; give --eeprom FILE", NULL);
  return 0;
}

enum option_id {
  OPT_HELP = 'h',
  OPT_ID = 256,
  OPT_PTY,
  OPT_PTY_LINK,
  OPT_SERIAL,
  OPT_BAUD,
  OPT_UDP,
  OPT_LISTEN,
  OPT_TCP_LISTEN,
  OPT_EEPROM,
  OPT_SEED,
  OPT_WHEEL_ERROR,
  OPT_WORLD,
  OPT_POSE,
  OPT_TRUTH,
  OPT_SENSORS,
  OPT_LANDMARKS,
  OPT_LASER_MOUNT,
  OPT_DEPTH_MOUNT,
  OPT_LANDMARK_MOUNT,
  OPT_CLOCK,
  OPT_LINK_DELAY,
  OPT_CLOCK_DRIFT,
  OPT_VISION
};

static const struct option long_options[] = {{"help", no_argument, NULL, OPT_HELP},
                                             {"id", required_argument, NULL, OPT_ID},
                                             {"pty", no_argument, NULL, OPT_PTY},
                                             {"pty-link", required_argument, NULL, OPT_PTY_LINK},
                                             {"serial", required_argument, NULL, OPT_SERIAL},
                                             {"baud", required_argument, NULL, OPT_BAUD},
                                             {"udp", required_argument, NULL, OPT_UDP},
                                             {"listen", required_argument, NULL, OPT_LISTEN},
                                             {"tcp-listen", required_argument, NULL, OPT_TCP_LISTEN},
                                             {"eeprom", required_argument, NULL, OPT_EEPROM},
                                             {"seed", required_argument, NULL, OPT_SEED},
                                             {"wheel-error", required_argument, NULL, OPT_WHEEL_ERROR},
                                             {"world", required_argument, NULL, OPT_WORLD},
                                             {"pose", required_argument, NULL, OPT_POSE},
                                             {"truth", required_argument, NULL, OPT_TRUTH},
                                             {"sensors", required_argument, NULL, OPT_SENSORS},
                                             {"landmarks", required_argument, NULL, OPT_LANDMARKS},
                                             {"laser-mount", required_argument, NULL, OPT_LASER_MOUNT},
                                             {"depth-mount", required_argument, NULL, OPT_DEPTH_MOUNT},
                                             {"landmark-mount", required_argument, NULL, OPT_LANDMARK_MOUNT},
                                             {"clock", required_argument, NULL, OPT_CLOCK},
                                             {"link-delay", required_argument, NULL, OPT_LINK_DELAY},
                                             {"clock-drift", required_argument, NULL, OPT_CLOCK_DRIFT},
                                             {"vision", required_argument, NULL, OPT_VISION},
                                             {NULL, 0, NULL, 0}};

/* "--name" of the option whose getopt value is val. */
static const char *option_name(int val, char *buffer, size_t size) {
  const struct option *opt;
  for (opt = long_options; opt->name; ++opt) {
    if (opt->val == val) {
      snprintf(buffer, size, "--%s", opt->name);
      return buffer;
    }
  }
  snprintf(buffer, size, "-%c", val);
  return buffer;
}

/* A file name that must not be empty (--world, --truth, --landmarks). */
static int take_file_name(const char **out, const char *value, const char *what, char *error, size_t size) {
  if (strlen(value) == 0) return fail(error, size, what, NULL);
  *out = value;
  return 0;
}

/* X,Y,YAW of a sensor on the robot (--laser-mount, --depth-mount, --landmark-mount): metres
 * ahead and left of the axle centre within 1 m, degrees within 180. */
static int take_mount(double out[3], const char *value, const char *name, char *error, size_t size) {
  char tail;
  char what[128];
  if (sscanf(value, "%lf,%lf,%lf%c", &out[0], &out[1], &out[2], &tail) != 3 || !(fabs(out[0]) <= 1.0) || !(fabs(out[1]) <= 1.0) ||
      !(fabs(out[2]) <= 180.0)) {
    snprintf(what, sizeof what, "%s needs X,Y,YAW (|x|, |y| <= 1 m ahead and left of the axle, |yaw| <= 180 deg), not", name);
    return fail(error, size, what, value);
  }
  return 0;
}

/* A whole number from lo to hi (--id, --listen, --tcp-listen). */
static int take_int(int *out, const char *value, long lo, long hi, const char *what, char *error, size_t size) {
  long number;
  if (parse_long(value, lo, hi, &number)) return fail(error, size, what, value);
  *out = (int)number;
  return 0;
}

/* One option with its value (NULL for flags). */
static int apply_option(robot_options *o, int id, const char *next, char *error, size_t size) {
  long value;
  char *end;
  char tail;
  switch (id) {
    case OPT_HELP: o->help = 1; return 0;
    case OPT_ID: return take_int(&o->id, next, 1, 255, "--id needs a number from 1 to 255, not", error, size);
    case OPT_PTY: return set_transport(o, TRANSPORT_PTY, error, size);
    case OPT_PTY_LINK: o->pty_link = next; return 0;
    case OPT_SERIAL: o->serial_device = next; return set_transport(o, TRANSPORT_SERIAL, error, size);
    case OPT_BAUD:
      if (parse_long(next, 50, 4000000, &value)) return fail(error, size, "--baud needs a baud rate, not", next);
      o->baud = value;
      o->baud_given = 1;
      return 0;
    case OPT_UDP: {
      const char *colon = strrchr(next, ':');
      size_t host_length = colon ? (size_t)(colon - next) : 0;
      if (set_transport(o, TRANSPORT_UDP, error, size)) return -1;
      if (!colon || host_length == 0 || host_length >= sizeof o->udp_host || parse_long(colon + 1, 1, 65535, &value))
        return fail(error, size, "--udp needs HOST:PORT, not", next);
      memcpy(o->udp_host, next, host_length);
      o->udp_host[host_length] = '\0';
      o->udp_port = (int)value;
      return 0;
    }
    case OPT_LISTEN: return take_int(&o->listen_port, next, 1, 65535, "--listen needs a port from 1 to 65535, not", error, size);
    case OPT_TCP_LISTEN:
      if (set_transport(o, TRANSPORT_TCP, error, size)) return -1;
      return take_int(&o->tcp_port, next, 1, 65535, "--tcp-listen needs a port from 1 to 65535, not", error, size);
    case OPT_EEPROM:
      if (strlen(next) == 0 || strlen(next) >= sizeof o->eeprom_path - 8)
        return fail(error, size, "--eeprom needs a file name of reasonable length", NULL);
      strcpy(o->eeprom_path, next);
      o->eeprom_given = 1;
      return 0;
    case OPT_SEED:
      errno = 0;
      o->seed = strtoull(next, &end, 10);
      if (errno || end == next || *end || next[0] == '-')
        return fail(error, size, "--seed needs a non-negative integer, not", next);
      o->seed_given = 1;
      return 0;
    case OPT_WHEEL_ERROR:
      o->wheel_error = strtod(next, &end);
      if (end == next || *end || o->wheel_error < -0.2 || o->wheel_error > 0.2)
        return fail(error, size, "--wheel-error needs a number from -0.2 to 0.2, not", next);
      return 0;
    case OPT_LINK_DELAY: {
      unsigned long latency, jitter = 0;
      int bad;
      errno = 0;
      latency = strtoul(next, &end, 10);
      bad = end == next || !isdigit((unsigned char)next[0]);
      if (!bad && *end == ',') {
        const char *j = end + 1;
        jitter = strtoul(j, &end, 10);
        bad = end == j || !isdigit((unsigned char)j[0]);
      }
      if (bad || errno || *end || latency > 2000 || jitter > latency)
        return fail(error, size, "--link-delay needs MS or MS,JITTER (0-2000 ms, jitter at most the delay), not", next);
      o->link_latency_ms = (unsigned)latency;
      o->link_jitter_ms = (unsigned)jitter;
      return 0;
    }
    case OPT_CLOCK_DRIFT:
      o->clock_drift_ppm = strtod(next, &end);
      if (end == next || *end || !(o->clock_drift_ppm >= -1000.0 && o->clock_drift_ppm <= 1000.0))
        return fail(error, size, "--clock-drift needs parts per million from -1000 to 1000, not", next);
      return 0;
    case OPT_VISION: {
      double *v = o->vision;
      if (sscanf(next, "%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4], &tail) != 5 || !(v[0] > 0.0 && v[0] <= 50.0) ||
          !(v[1] >= 0.0 && v[1] <= 10.0) || !(v[2] >= 0.0 && v[2] <= 90.0) || !(v[3] >= 0.0 && v[3] <= 180.0) ||
          !(v[4] >= 0.0 && v[4] <= 1.0))
        return fail(error, size,
                    "--vision needs HZ,LATENCY,SIGMA,BOUND,DROPOUT (0-50 Hz, 0-10 s, 0-90 and 0-180 degrees, 0-1), not", next);
      o->vision_given = 1;
      return 0;
    }
    case OPT_WORLD: return take_file_name(&o->world_path, next, "--world needs a file name", error, size);
    case OPT_LASER_MOUNT: return take_mount(o->laser_mount, next, "--laser-mount", error, size);
    case OPT_DEPTH_MOUNT: return take_mount(o->depth_mount, next, "--depth-mount", error, size);
    case OPT_LANDMARK_MOUNT: return take_mount(o->landmark_mount, next, "--landmark-mount", error, size);
    case OPT_POSE:
      if (sscanf(next, "%lf,%lf,%lf%c", &o->pose[0], &o->pose[1], &o->pose[2], &tail) != 3 || !isfinite(o->pose[0]) ||
          !isfinite(o->pose[1]) || !isfinite(o->pose[2]))
        return fail(error, size, "--pose needs X,Y,THETA (metres, metres, radians), not", next);
      o->pose_given = 1;
      return 0;
    case OPT_TRUTH: return take_file_name(&o->truth_path, next, "--truth needs a file name", error, size);
    case OPT_SENSORS:
      if (sim_sensor_set_parse(next, &o->sensors, error, size) != 0) return -1;
      o->sensors_given = 1;
      return 0;
    case OPT_LANDMARKS: return take_file_name(&o->landmarks_path, next, "--landmarks needs a file name", error, size);
    case OPT_CLOCK: {
      const char *colon = strrchr(next, ':');
      long slot;
      if (!colon || colon == next || (size_t)(colon - next) >= sizeof o->clock_path)
        return fail(error, size, "--clock needs FILE:SLOT, not", next);
      errno = 0;
      slot = strtol(colon + 1, &end, 10);
      if (errno || end == colon + 1 || *end || slot < 0 || slot >= SIM_CLOCK_SLOTS)
        return fail(error, size, "--clock needs a slot from 0 to 63 after the colon, not", next);
      memcpy(o->clock_path, next, (size_t)(colon - next));
      o->clock_path[colon - next] = '\0';
      o->clock_slot = (int)slot;
      return 0;
    }
    default: return fail(error, size, "unknown argument", NULL);
  }
}

int options_parse(robot_options *o, int argc, char **argv, char *error, size_t size) {
  char name[32];
  int id;
  memset(o, 0, sizeof *o);
  o->baud = 115200;
  o->wheel_error = 0.002;
  o->sensors = SIM_SENSORS_DEFAULT;
  /* "-": arguments that are not options come back as 1, in order; ":": a missing value
   * comes back as ':' (no message of getopt's own: opterr 0). optind 0 starts afresh. */
  optind = 0;
  opterr = 0;
  while ((id = getopt_long(argc, argv, "-:h", long_options, NULL)) != -1) {
    if (id == 1) return fail(error, size, "unknown argument", optarg);
    if (id == ':') return fail(error, size, "missing value after", option_name(optopt, name, sizeof name));
    if (id == '?') return fail(error, size, "unknown argument", argv[optind - 1]);
    if (apply_option(o, id, optarg, error, size) != 0) return -1;
  }
  if (o->help) return 0;
  if (o->id == 0) return fail(error, size, "--id N is required", NULL);
  if (o->transport == TRANSPORT_NONE)
    return fail(error, size, "give one transport: --pty, --serial, --udp or --tcp-listen", NULL);
  if (o->pty_link && o->transport != TRANSPORT_PTY) return fail(error, size, "--pty-link goes with --pty", NULL);
  if (o->baud_given && o->transport != TRANSPORT_SERIAL) return fail(error, size, "--baud goes with --serial", NULL);
  if (o->listen_port && o->transport != TRANSPORT_UDP) return fail(error, size, "--listen goes with --udp", NULL);
  if (o->truth_path && !o->world_path) return fail(error, size, "--truth goes with --world", NULL);
  if ((o->sensors & SIM_SENSOR_DEPTH) && !o->world_path)
    return fail(error, size, "the depth camera needs --world (the default room has no floor or wall height)", NULL);
  if (o->landmarks_path && !o->world_path) return fail(error, size, "--landmarks goes with --world", NULL);
  if (o->landmarks_path && !(o->sensors & SIM_SENSOR_LANDMARKS))
    return fail(error, size, "--landmarks needs the landmarks sensor in --sensors", NULL);
  if (o->sensors_given && (o->sensors & SIM_SENSOR_LANDMARKS) && !o->world_path)
    return fail(error, size, "the landmark sensor needs --world (the default room has no landmarks)", NULL);
  if (o->vision_given && !(o->sensors & SIM_SENSOR_VISION))
    return fail(error, size, "--vision needs the vision sensor in --sensors", NULL);
  if (!o->seed_given) o->seed = (uint64_t)o->id;
  if (!o->eeprom_path[0] && default_eeprom_path(o, error, size)) return -1;
  return 0;
}
