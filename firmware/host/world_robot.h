/* A simulated robot in a world of the Cairn simulator (core/sim): the real firmware
 * (cr_robot) with its HAL fed by a cairn::sim::Robot's body and sensors, in an
 * occupancy-grid, line-map or floor-plan world — cairn-robot's plain room is one of
 * them, resources/maps/room.xml. The C interface is what cairn-robot's main.c calls;
 * the implementation is C++ (world_robot.cpp); the firmware itself stays C99.
 * Everything lives in the struct, so a program can run many robots; the console can
 * embed them, passing bytes through its in-memory transport. */
#ifndef WORLD_ROBOT_H
#define WORLD_ROBOT_H

#include <stddef.h>
#include <stdint.h>

#include "cr_robot.h"
#include "eeprom_file.h"
#include "sensor_set.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The simulated hardware: geometry, systematic errors, sensor counts and noise. */
typedef struct sim_config {
  /* Nominal geometry: must match the firmware's dead-reckoning defaults. */
  double wheel_diameter, wheel_base, gear_ratio, pulses_per_rev;
  /* Systematic errors: true diameter = nominal * (1 + error); same for the base. */
  double left_wheel_error, right_wheel_error, wheel_base_error;
  double top_speed;           /* wheel surface speed at 100 % duty, m/s */
  double motor_time_constant; /* s */
  double radius;              /* body radius for collisions and bumpers, m */
  uint64_t seed;              /* sensor noise; 0 = the robot ID */
  int ultrasonic_count, infrared_count;
  double ring_radius;                                   /* ultrasonic and infrared sit on this ring, m */
  double ultrasonic_sigma, infrared_sigma, laser_sigma; /* m */
  /* Where the laser, the depth camera and the landmark reader sit on the robot: x, y (m,
   * ahead and left of the axle centre), yaw (rad). */
  double laser_mount[3], depth_mount[3], landmark_mount[3];
  double compass_sigma_deg;
  double gps_sigma;                      /* m */
  double gps_origin_lat, gps_origin_lon; /* degrees, at the world origin */
  double battery_capacity_ah;
  unsigned sensors;       /* SIM_SENSOR_* bits (sensor_set.h): the sensors fitted */
  double clock_drift_ppm; /* the firmware clock (now_ms) runs this many ppm fast */
  /* The vision heading (SIM_SENSOR_VISION): frames a second, seconds from acquisition to
   * the result, its Gaussian error and the bound that error is clipped to (degrees), the
   * share of frames without a result. */
  double vision_rate_hz, vision_latency_s, vision_sigma_deg, vision_bound_deg, vision_dropout;
} sim_config;

/* The robot cairn-robot simulates: 0.1 m wheels, 0.35 m base, 30:1, 500 pulses, wheels
 * 0.2 % larger and smaller than nominal and the base 0.5 % wider, 8 ultrasonic and 4
 * infrared on a 0.18 m ring, 7 Ah, GPS around Zagreb, the simulator's vision heading
 * (5 Hz, 0.2 s late, 0.3° within ±1°, 5 % dropped), SIM_SENSORS_DEFAULT. */
void sim_config_defaults(sim_config *config);

/* Receives the firmware's outgoing bytes; returns how many it took. */
typedef size_t (*cr_sim_write_fn)(void *context, const uint8_t *bytes, size_t n);

typedef struct cr_world_robot cr_world_robot;

/* Loads world_path (MAPINFO/LINEMAP .xml, map_server .yaml, or a floor plan at 2 cm/px)
 * and, unless NULL, the landmarks of landmarks_path ("ID X Y" lines, World::loadLandmarks)
 * and starts the firmware in it. pose = {x, y, theta} in the world frame (metres,
 * radians), or NULL for a free spot near the world's centre. config supplies the
 * geometry, errors, noise and seed. eeprom_path follows sim_eeprom_open: an existing
 * file that is not an EEPROM image is refused untouched. NULL on failure, with a
 * one-line reason in error. */
cr_world_robot *cr_world_robot_create(const char *world_path, const char *landmarks_path, const double *pose,
                                      const sim_config *config, uint8_t id, const char *eeprom_path, cr_sim_write_fn write,
                                      void *write_context, char *error, size_t error_size);
void cr_world_robot_destroy(cr_world_robot *robot);
void cr_world_robot_receive(cr_world_robot *robot, const uint8_t *bytes, size_t n);
/* Advances the simulated body by one firmware tick, then runs the firmware tick. */
void cr_world_robot_step(cr_world_robot *robot);
uint8_t cr_world_robot_tick_ms(const cr_world_robot *robot);
cr_robot *cr_world_robot_firmware(cr_world_robot *robot);
/* Where the corrupt EEPROM image found at start-up was copied before the firmware
 * replaced it with defaults (sim_eeprom_keep_copy), or NULL when there was none. */
const char *cr_world_robot_eeprom_copy(const cr_world_robot *robot);
/* The true pose (ground truth). */
void cr_world_robot_pose(const cr_world_robot *robot, double *x, double *y, double *theta);

#ifdef __cplusplus
}

namespace cairn::sim {
class Robot;
class World;
}  // namespace cairn::sim

/* In-process use (tests, the console): a robot in an already loaded world, which must
 * outlive it. slip_sigma ≥ 0 replaces the simulator's random wheel-slip noise
 * (metres per √metre; sim_config has no field for it). */
cr_world_robot *cr_world_robot_create_in(const cairn::sim::World &world, const double *pose, const sim_config *config, uint8_t id,
                                         const char *eeprom_path, cr_sim_write_fn write, void *write_context, char *error,
                                         size_t error_size, double slip_sigma = -1.0);
const cairn::sim::Robot &cr_world_robot_body(const cr_world_robot *robot);
#endif
#endif
