/* A simulated robot in a world loaded by the Cairn simulator (core/sim): the real
 * firmware (cr_robot) with its HAL fed by a cairn::sim::Robot's body and sensors —
 * occupancy-grid, line-map or floor-plan worlds instead of the fixed 8 m x 6 m room of
 * sim_robot.h. The C interface is what cairn-robot's main.c calls; the implementation
 * is C++ (world_robot.cpp); the firmware itself stays C99. */
#ifndef WORLD_ROBOT_H
#define WORLD_ROBOT_H

#include <stddef.h>
#include <stdint.h>

#include "cr_robot.h"
#include "sim_body.h"
#include "sim_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cr_world_robot cr_world_robot;

/* Loads world_path (MAPINFO/LINEMAP .xml, map_server .yaml, or a floor plan at 2 cm/px)
 * and, unless NULL, the landmarks of landmarks_path ("ID X Y" lines, World::loadLandmarks)
 * and starts the firmware in it. pose = {x, y, theta} in the world frame (metres,
 * radians), or NULL for a free spot near the world's centre. config supplies the
 * geometry, errors, noise and seed (its start pose is ignored). NULL on failure, with
 * a one-line reason in error. */
cr_world_robot *cr_world_robot_create(const char *world_path, const char *landmarks_path, const double *pose,
                                      const sim_config *config, uint8_t id, const char *eeprom_path,
                                      cr_sim_write_fn write, void *write_context, char *error, size_t error_size);
void cr_world_robot_destroy(cr_world_robot *robot);
void cr_world_robot_receive(cr_world_robot *robot, const uint8_t *bytes, size_t n);
/* Advances the simulated body by one firmware tick, then runs the firmware tick. */
void cr_world_robot_step(cr_world_robot *robot);
uint8_t cr_world_robot_tick_ms(const cr_world_robot *robot);
cr_robot *cr_world_robot_firmware(cr_world_robot *robot);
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
cr_world_robot *cr_world_robot_create_in(const cairn::sim::World &world, const double *pose, const sim_config *config,
                                         uint8_t id, const char *eeprom_path, cr_sim_write_fn write,
                                         void *write_context, char *error, size_t error_size,
                                         double slip_sigma = -1.0);
const cairn::sim::Robot &cr_world_robot_body(const cr_world_robot *robot);
#endif
#endif
