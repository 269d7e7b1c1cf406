/* The host simulator's world: a room of wall segments and ray casting against it. */
#ifndef SIM_WORLD_H
#define SIM_WORLD_H

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_MAX_WALLS 32

typedef struct sim_segment {
    double ax, ay, bx, by;
} sim_segment;

typedef struct sim_world {
    sim_segment walls[SIM_MAX_WALLS];
    int wall_count;
} sim_world;

/* An 8 m x 6 m room centred on the origin with a 0.5 m square pillar at (2, 1). */
void sim_world_init_room(sim_world *world);
/* Adds an axis-aligned box (pillar, obstacle) given its centre and side lengths. */
int sim_world_add_box(sim_world *world, double cx, double cy, double width, double height);
/* Distance along the ray from (x, y) at angle (rad) to the first wall, or -1 when
 * nothing lies within max_range. */
double sim_world_cast(const sim_world *world, double x, double y, double angle, double max_range);
/* Distance from (x, y) to the nearest wall; *direction gets the angle towards it. */
double sim_world_clearance(const sim_world *world, double x, double y, double *direction);

#ifdef __cplusplus
}
#endif
#endif
