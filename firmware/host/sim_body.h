/* Physics of one simulated differential-drive robot: first-order motors, wheels with
 * a small systematic diameter error (so odometry drifts like a real robot), walls that
 * stop the body, a slowly draining battery, and the noise source for its sensors. */
#ifndef SIM_BODY_H
#define SIM_BODY_H

#include <stdint.h>

#include "sensor_set.h"
#include "sim_world.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sim_config {
    /* Nominal geometry: must match the firmware's dead-reckoning defaults. */
    double wheel_diameter, wheel_base, gear_ratio, pulses_per_rev;
    /* Systematic errors: true diameter = nominal * (1 + error); same for the base. */
    double left_wheel_error, right_wheel_error, wheel_base_error;
    double top_speed;           /* wheel surface speed at 100 % duty, m/s */
    double motor_time_constant; /* s */
    double radius;              /* body radius for collisions and bumpers, m */
    double start_x, start_y, start_theta;
    uint64_t seed;
    /* Sensor hardware: counts and noise. */
    int ultrasonic_count, infrared_count;
    double ring_radius;         /* ultrasonic and infrared sit on this ring, m */
    double ultrasonic_sigma, infrared_sigma, laser_sigma; /* m */
    double compass_sigma_deg;
    double gps_sigma;           /* m */
    double gps_origin_lat, gps_origin_lon; /* degrees */
    double battery_capacity_ah;
    unsigned sensors;           /* SIM_SENSOR_* bits (sensor_set.h): the sensors fitted */
} sim_config;

void sim_config_defaults(sim_config *config);

typedef struct sim_rng {
    uint64_t state;
} sim_rng;

void sim_rng_seed(sim_rng *rng, uint64_t seed);
double sim_rng_uniform(sim_rng *rng); /* [0, 1) */
double sim_rng_gaussian(sim_rng *rng, double sigma);

typedef struct sim_body {
    double x, y, theta;             /* true pose */
    double wheel_rate_left, wheel_rate_right; /* wheel angular speed, rad/s */
    double duty_left, duty_right;   /* percent, from the motor driver */
    double encoder_left, encoder_right; /* counts, fractional */
    double v, w;                    /* true body velocity */
    double accel;                   /* longitudinal acceleration, m/s^2 */
    double state_of_charge;         /* 0..1 */
    double current;                 /* A */
    int blocked;                    /* a wall stopped the last step */
    sim_rng rng;
} sim_body;

void sim_body_init(sim_body *body, const sim_config *config);
void sim_body_step(sim_body *body, const sim_world *world, const sim_config *config, double dt);
double sim_body_voltage(const sim_body *body);

#ifdef __cplusplus
}
#endif
#endif
