#include "sim_world.h"

#include <math.h>

static int add_wall(sim_world *world, double ax, double ay, double bx, double by)
{
    sim_segment *s;
    if (world->wall_count >= SIM_MAX_WALLS)
        return -1;
    s = &world->walls[world->wall_count++];
    s->ax = ax;
    s->ay = ay;
    s->bx = bx;
    s->by = by;
    return 0;
}

int sim_world_add_box(sim_world *world, double cx, double cy, double width, double height)
{
    double x0 = cx - width / 2, x1 = cx + width / 2, y0 = cy - height / 2, y1 = cy + height / 2;
    if (world->wall_count + 4 > SIM_MAX_WALLS)
        return -1;
    add_wall(world, x0, y0, x1, y0);
    add_wall(world, x1, y0, x1, y1);
    add_wall(world, x1, y1, x0, y1);
    add_wall(world, x0, y1, x0, y0);
    return 0;
}

void sim_world_init_room(sim_world *world)
{
    world->wall_count = 0;
    sim_world_add_box(world, 0.0, 0.0, 8.0, 6.0);
    sim_world_add_box(world, 2.0, 1.0, 0.5, 0.5);
}

double sim_world_cast(const sim_world *world, double x, double y, double angle, double max_range)
{
    double dx = cos(angle), dy = sin(angle);
    double best = -1.0;
    int i;
    for (i = 0; i < world->wall_count; ++i) {
        const sim_segment *s = &world->walls[i];
        double ex = s->bx - s->ax, ey = s->by - s->ay;
        double denom = dx * ey - dy * ex;
        double t, u;
        if (fabs(denom) < 1e-12)
            continue; /* parallel */
        /* Solve (x,y) + t d = a + u e. */
        t = ((s->ax - x) * ey - (s->ay - y) * ex) / denom;
        u = ((s->ax - x) * dy - (s->ay - y) * dx) / denom;
        if (t < 0.0 || u < 0.0 || u > 1.0)
            continue;
        if (t <= max_range && (best < 0.0 || t < best))
            best = t;
    }
    return best;
}

double sim_world_clearance(const sim_world *world, double x, double y, double *direction)
{
    double best = INFINITY;
    int i;
    for (i = 0; i < world->wall_count; ++i) {
        const sim_segment *s = &world->walls[i];
        double ex = s->bx - s->ax, ey = s->by - s->ay;
        double length2 = ex * ex + ey * ey;
        double u = length2 > 0.0 ? ((x - s->ax) * ex + (y - s->ay) * ey) / length2 : 0.0;
        double px, py, d;
        if (u < 0.0)
            u = 0.0;
        if (u > 1.0)
            u = 1.0;
        px = s->ax + u * ex;
        py = s->ay + u * ey;
        d = hypot(px - x, py - y);
        if (d < best) {
            best = d;
            if (direction)
                *direction = atan2(py - y, px - x);
        }
    }
    return best;
}
