#include "sim_robot.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define EARTH_RADIUS_M 6371000.0
#define HORIZONTAL_FIELD_UT 22.0
#define VERTICAL_FIELD_UT 42.0
#define SPEED_OF_SOUND 343.0

static cr_sim_robot *self(void *user)
{
    return (cr_sim_robot *)user;
}

static uint32_t hal_now_ms(void *user)
{
    return self(user)->now_ms;
}

static size_t hal_write(void *user, const uint8_t *bytes, size_t n)
{
    cr_sim_robot *r = self(user);
    return r->write ? r->write(r->write_context, bytes, n) : n;
}

static int hal_eeprom_read(void *user, uint16_t address, uint8_t *bytes, uint16_t n)
{
    return sim_eeprom_read(&self(user)->eeprom, address, bytes, n);
}

static int hal_eeprom_write(void *user, uint16_t address, const uint8_t *bytes, uint16_t n)
{
    return sim_eeprom_write(&self(user)->eeprom, address, bytes, n);
}

static int hal_motor_output(void *user, const cr_motor_output *out)
{
    cr_sim_robot *r = self(user);
    r->body.duty_left = out->left_duty_percent;
    r->body.duty_right = out->right_duty_percent;
    return 0;
}

static int hal_motor_status(void *user, cr_motor_status *status)
{
    const sim_body *b = &self(user)->body;
    status->left_current_dA = (uint8_t)(fabs(b->duty_left) * 0.25 + 0.5);
    status->right_current_dA = (uint8_t)(fabs(b->duty_right) * 0.25 + 0.5);
    status->temperature_c = (uint8_t)(30.0 + (fabs(b->duty_left) + fabs(b->duty_right)) * 0.05);
    return 0;
}

static int hal_encoders(void *user, int32_t *left, int32_t *right)
{
    const sim_body *b = &self(user)->body;
    *left = (int32_t)(int64_t)floor(b->encoder_left);
    *right = (int32_t)(int64_t)floor(b->encoder_right);
    return 0;
}

/* Range from a ring sensor at bearing 2 pi i / n, measured from the ring. */
static double ring_range(cr_sim_robot *r, int index, int count, double max_range, double sigma)
{
    double bearing = 2.0 * M_PI * index / count;
    double angle = r->body.theta + bearing;
    double sx = r->body.x + r->config.ring_radius * cos(angle);
    double sy = r->body.y + r->config.ring_radius * sin(angle);
    double range = sim_world_cast(r->world, sx, sy, angle, max_range);
    if (range < 0.0)
        return -1.0;
    range += sim_rng_gaussian(&r->body.rng, sigma);
    return range > 0.0 ? range : 0.001;
}

static int hal_ultrasonic(void *user, uint8_t index, uint16_t max_echo_us, uint16_t *echo_us)
{
    cr_sim_robot *r = self(user);
    double max_range = max_echo_us * 1e-6 * SPEED_OF_SOUND / 2.0;
    double range;
    if (index >= r->config.ultrasonic_count)
        return -1; /* no such transducer on this body */
    range = ring_range(r, index, r->config.ultrasonic_count, max_range, r->config.ultrasonic_sigma);
    *echo_us = range < 0.0 ? 0 : (uint16_t)(2.0 * range / SPEED_OF_SOUND * 1e6 + 0.5);
    return 0;
}

static int hal_infrared(void *user, uint8_t index, uint16_t *range_mm)
{
    cr_sim_robot *r = self(user);
    double range;
    if (index >= r->config.infrared_count)
        return -1;
    range = ring_range(r, index, r->config.infrared_count, 10.0, r->config.infrared_sigma);
    *range_mm = range < 0.0 ? 0 : (uint16_t)(range * 1000.0 + 0.5);
    return 0;
}

static int hal_bumpers(void *user, uint8_t *pressed)
{
    cr_sim_robot *r = self(user);
    double direction = 0.0;
    double clearance = sim_world_clearance(r->world, r->body.x, r->body.y, &direction);
    *pressed = 0;
    if (clearance < r->config.radius + 0.005) {
        double relative = atan2(sin(direction - r->body.theta), cos(direction - r->body.theta));
        *pressed = fabs(relative) < M_PI / 2 ? 0x01u : 0x02u; /* front, rear */
    }
    return 0;
}

static int hal_compass(void *user, cr_compass_sample *sample)
{
    cr_sim_robot *r = self(user);
    /* World x points east, y north; the compass measures clockwise from north. */
    double heading = 90.0 - r->body.theta * 180.0 / M_PI + sim_rng_gaussian(&r->body.rng, r->config.compass_sigma_deg);
    heading = fmod(heading, 360.0);
    if (heading < 0.0)
        heading += 360.0;
    sample->heading_deg = (float)heading;
    sample->mx_ut = (float)(HORIZONTAL_FIELD_UT * sin(r->body.theta) + sim_rng_gaussian(&r->body.rng, 0.2));
    sample->my_ut = (float)(HORIZONTAL_FIELD_UT * cos(r->body.theta) + sim_rng_gaussian(&r->body.rng, 0.2));
    sample->mz_ut = (float)(VERTICAL_FIELD_UT + sim_rng_gaussian(&r->body.rng, 0.2));
    return 0;
}

static int hal_imu(void *user, cr_imu_sample *sample)
{
    cr_sim_robot *r = self(user);
    sim_rng *rng = &r->body.rng;
    sample->ax = (float)(r->body.accel + sim_rng_gaussian(rng, 0.02));
    sample->ay = (float)(r->body.v * r->body.w + sim_rng_gaussian(rng, 0.02));
    sample->az = (float)(9.80665 + sim_rng_gaussian(rng, 0.02));
    sample->gx = (float)sim_rng_gaussian(rng, 0.002);
    sample->gy = (float)sim_rng_gaussian(rng, 0.002);
    sample->gz = (float)(r->body.w + 0.001 + sim_rng_gaussian(rng, 0.002)); /* small bias */
    return 0;
}

static int hal_battery(void *user, cr_battery_sample *sample)
{
    cr_sim_robot *r = self(user);
    sample->voltage_v = (float)(sim_body_voltage(&r->body) + sim_rng_gaussian(&r->body.rng, 0.01));
    sample->current_a = (float)r->body.current;
    return 0;
}

static int hal_gps(void *user, cr_gps_sample *sample)
{
    cr_sim_robot *r = self(user);
    double x = r->body.x + sim_rng_gaussian(&r->body.rng, r->config.gps_sigma);
    double y = r->body.y + sim_rng_gaussian(&r->body.rng, r->config.gps_sigma);
    double lat = r->config.gps_origin_lat + y / EARTH_RADIUS_M * 180.0 / M_PI;
    double lon = r->config.gps_origin_lon + x / (EARTH_RADIUS_M * cos(lat * M_PI / 180.0)) * 180.0 / M_PI;
    sample->lat_e7 = (int32_t)floor(lat * 1e7 + 0.5);
    sample->lon_e7 = (int32_t)floor(lon * 1e7 + 0.5);
    sample->alt_cm = 12000;
    sample->fix = 2;
    sample->satellites = 9;
    return 0;
}

static int hal_laser(void *user, const cr_laser_request *request, uint16_t *ranges_mm)
{
    cr_sim_robot *r = self(user);
    double max_range = request->max_range_mm * 1e-3;
    uint16_t i;
    for (i = 0; i < request->count; ++i) {
        double bearing = (request->angle_min_cdeg + (double)i * request->angle_step_cdeg) * M_PI / 18000.0;
        double range = sim_world_cast(r->world, r->body.x, r->body.y, r->body.theta + bearing, max_range);
        if (range >= 0.0)
            range += sim_rng_gaussian(&r->body.rng, r->config.laser_sigma);
        ranges_mm[i] = (range <= 0.0 || range > max_range) ? 0 : (uint16_t)(range * 1000.0 + 0.5);
    }
    return 0;
}

int cr_sim_robot_init(cr_sim_robot *robot, const sim_world *world, const sim_config *config, uint8_t id,
                      const char *eeprom_path, cr_sim_write_fn write, void *write_context)
{
    cr_hal *hal = &robot->hal;
    robot->world = world;
    robot->config = *config;
    robot->write = write;
    robot->write_context = write_context;
    robot->now_ms = 0;
    sim_body_init(&robot->body, config);
    if (sim_eeprom_open(&robot->eeprom, eeprom_path) != 0)
        return -1;
    memset(hal, 0, sizeof *hal);
    hal->user = robot;
    hal->now_ms = hal_now_ms;
    hal->write = hal_write;
    hal->eeprom_read = hal_eeprom_read;
    hal->eeprom_write = hal_eeprom_write;
    hal->motor_output = hal_motor_output;
    hal->motor_status = hal_motor_status;
    hal->encoders = hal_encoders;
    hal->ultrasonic_echo = hal_ultrasonic;
    hal->infrared_range = hal_infrared;
    hal->bumpers = hal_bumpers;
    hal->compass = hal_compass;
    hal->imu = hal_imu;
    hal->battery = hal_battery;
    hal->gps = hal_gps;
    hal->laser_scan = hal_laser;
    sim_sensor_set_apply(hal, config->sensors);
    cr_robot_init(&robot->firmware, hal, id);
    return 0;
}

void cr_sim_robot_receive(cr_sim_robot *robot, const uint8_t *bytes, size_t n)
{
    cr_robot_receive(&robot->firmware, bytes, n);
}

uint8_t cr_sim_robot_tick_ms(const cr_sim_robot *robot)
{
    return cr_robot_tick_ms(&robot->firmware);
}

void cr_sim_robot_step(cr_sim_robot *robot)
{
    uint8_t tick_ms = cr_robot_tick_ms(&robot->firmware);
    sim_body_step(&robot->body, robot->world, &robot->config, tick_ms * 1e-3);
    robot->now_ms += tick_ms;
    cr_robot_tick(&robot->firmware);
}
