#include "sensor_set.h"

#include <stdio.h>
#include <string.h>

static const struct {
    const char *name;
    unsigned bit;
} sensor_table[] = {
    {"laser", SIM_SENSOR_LASER},     {"ultrasonic", SIM_SENSOR_ULTRASONIC}, {"infrared", SIM_SENSOR_INFRARED},
    {"bumpers", SIM_SENSOR_BUMPERS}, {"compass", SIM_SENSOR_COMPASS},       {"imu", SIM_SENSOR_IMU},
    {"gps", SIM_SENSOR_GPS},         {"battery", SIM_SENSOR_BATTERY},       {"depth", SIM_SENSOR_DEPTH},
    {"landmarks", SIM_SENSOR_LANDMARKS},
};

const char *sim_sensor_names(void)
{
    return "laser, ultrasonic, infrared, bumpers, compass, imu, gps, battery, depth, landmarks";
}

int sim_sensor_set_parse(const char *list, unsigned *mask, char *error, size_t error_size)
{
    unsigned set = 0;
    const char *p = list;
    if (!list || !*list) {
        snprintf(error, error_size, "--sensors needs a comma-separated list of: %s", sim_sensor_names());
        return -1;
    }
    for (;;) {
        const char *end = strchr(p, ',');
        size_t length = end ? (size_t)(end - p) : strlen(p);
        size_t i;
        unsigned bit = 0;
        for (i = 0; i < sizeof sensor_table / sizeof sensor_table[0]; ++i)
            if (strlen(sensor_table[i].name) == length && strncmp(sensor_table[i].name, p, length) == 0)
                bit = sensor_table[i].bit;
        if (length == 0) {
            snprintf(error, error_size, "--sensors has an empty entry in \"%s\"", list);
            return -1;
        }
        if (!bit) {
            snprintf(error, error_size, "--sensors: unknown sensor \"%.*s\" (known: %s)", (int)length, p,
                     sim_sensor_names());
            return -1;
        }
        if (set & bit) {
            snprintf(error, error_size, "--sensors names \"%.*s\" twice", (int)length, p);
            return -1;
        }
        set |= bit;
        if (!end)
            break;
        p = end + 1;
    }
    *mask = set;
    return 0;
}

void sim_sensor_set_apply(cr_hal *hal, unsigned mask)
{
    if (!(mask & SIM_SENSOR_LASER))
        hal->laser_scan = NULL;
    if (!(mask & SIM_SENSOR_ULTRASONIC))
        hal->ultrasonic_echo = NULL;
    if (!(mask & SIM_SENSOR_INFRARED))
        hal->infrared_range = NULL;
    if (!(mask & SIM_SENSOR_BUMPERS))
        hal->bumpers = NULL;
    if (!(mask & SIM_SENSOR_COMPASS))
        hal->compass = NULL;
    if (!(mask & SIM_SENSOR_IMU))
        hal->imu = NULL;
    if (!(mask & SIM_SENSOR_GPS))
        hal->gps = NULL;
    if (!(mask & SIM_SENSOR_BATTERY))
        hal->battery = NULL;
    if (!(mask & SIM_SENSOR_DEPTH))
        hal->depth_cloud = NULL;
    if (!(mask & SIM_SENSOR_LANDMARKS))
        hal->landmarks = NULL;
}
