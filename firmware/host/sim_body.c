#include "sim_body.h"

#include <math.h>
#include <stddef.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void sim_config_defaults(sim_config *c)
{
    c->wheel_diameter = 0.1;
    c->wheel_base = 0.35;
    c->gear_ratio = 30.0;
    c->pulses_per_rev = 500.0;
    c->left_wheel_error = 0.002;
    c->right_wheel_error = -0.002;
    c->wheel_base_error = 0.005;
    c->top_speed = 1.0;
    c->motor_time_constant = 0.1;
    c->radius = 0.2;
    c->start_x = 0.0;
    c->start_y = 0.0;
    c->start_theta = 0.0;
    c->seed = 1;
    c->ultrasonic_count = 8;
    c->infrared_count = 4;
    c->ring_radius = 0.18;
    c->ultrasonic_sigma = 0.01;
    c->infrared_sigma = 0.005;
    c->laser_sigma = 0.01;
    c->compass_sigma_deg = 0.5;
    c->gps_sigma = 0.3;
    c->gps_origin_lat = 45.815;
    c->gps_origin_lon = 15.9819;
    c->battery_capacity_ah = 7.0;
    c->sensors = SIM_SENSORS_DEFAULT;
}

/* xorshift64*: small, fast and good enough for sensor noise. */
void sim_rng_seed(sim_rng *rng, uint64_t seed)
{
    rng->state = seed ? seed * 0x9E3779B97F4A7C15ull : 0x9E3779B97F4A7C15ull;
}

double sim_rng_uniform(sim_rng *rng)
{
    uint64_t x = rng->state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    rng->state = x;
    return (double)((x * 0x2545F4914F6CDD1Dull) >> 11) / 9007199254740992.0;
}

double sim_rng_gaussian(sim_rng *rng, double sigma)
{
    double u1 = sim_rng_uniform(rng), u2 = sim_rng_uniform(rng);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sigma * sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

void sim_body_init(sim_body *body, const sim_config *c)
{
    body->x = c->start_x;
    body->y = c->start_y;
    body->theta = c->start_theta;
    body->wheel_rate_left = body->wheel_rate_right = 0.0;
    body->duty_left = body->duty_right = 0.0;
    body->encoder_left = body->encoder_right = 0.0;
    body->v = body->w = body->accel = 0.0;
    body->state_of_charge = 1.0;
    body->current = 0.0;
    body->blocked = 0;
    sim_rng_seed(&body->rng, c->seed);
}

double sim_body_voltage(const sim_body *body)
{
    return 11.2 + 1.6 * body->state_of_charge - 0.05 * body->current;
}

void sim_body_step(sim_body *body, const sim_world *world, const sim_config *c, double dt)
{
    /* Duty sets the motor's speed target; the wheel follows with a first-order lag. */
    double nominal_radius = c->wheel_diameter / 2.0;
    double full_rate = c->top_speed / nominal_radius;
    double blend = 1.0 - exp(-dt / c->motor_time_constant);
    double counts_per_radian = c->gear_ratio * c->pulses_per_rev / (2.0 * M_PI);
    double left_radius = nominal_radius * (1.0 + c->left_wheel_error);
    double right_radius = nominal_radius * (1.0 + c->right_wheel_error);
    double base = c->wheel_base * (1.0 + c->wheel_base_error);
    double v_left, v_right, v, w, heading, nx, ny, clearance_now;
    double previous_v = body->v;

    body->wheel_rate_left += (body->duty_left / 100.0 * full_rate - body->wheel_rate_left) * blend;
    body->wheel_rate_right += (body->duty_right / 100.0 * full_rate - body->wheel_rate_right) * blend;
    /* Encoders count wheel rotation whether or not the wheels slip. */
    body->encoder_left += body->wheel_rate_left * dt * counts_per_radian;
    body->encoder_right += body->wheel_rate_right * dt * counts_per_radian;

    v_left = body->wheel_rate_left * left_radius;
    v_right = body->wheel_rate_right * right_radius;
    v = 0.5 * (v_left + v_right);
    w = (v_right - v_left) / base;
    heading = body->theta + 0.5 * w * dt;
    nx = body->x + v * dt * cos(heading);
    ny = body->y + v * dt * sin(heading);
    clearance_now = sim_world_clearance(world, body->x, body->y, NULL);
    /* A wall stops the body unless the move takes it away from the wall. */
    body->blocked = sim_world_clearance(world, nx, ny, NULL) < c->radius &&
                    sim_world_clearance(world, nx, ny, NULL) <= clearance_now;
    if (!body->blocked) {
        body->x = nx;
        body->y = ny;
    } else {
        v = 0.0;
    }
    body->theta = atan2(sin(body->theta + w * dt), cos(body->theta + w * dt));
    body->v = v;
    body->w = w;
    body->accel = dt > 0.0 ? (v - previous_v) / dt : 0.0;

    body->current = 0.4 + 1.5 * (fabs(body->duty_left) + fabs(body->duty_right)) / 100.0;
    body->state_of_charge -= body->current * dt / 3600.0 / c->battery_capacity_ah;
    if (body->state_of_charge < 0.0)
        body->state_of_charge = 0.0;
}
