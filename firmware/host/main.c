/* cairn-robot: the Cairn firmware on simulated hardware, in real time. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "options.h"
#include "sim_robot.h"
#include "transport.h"
#include "world_robot.h"

/* Set by the signal handler; the only mutable global, as a handler needs one. */
static volatile sig_atomic_t stop_requested = 0;

static void on_stop_signal(int signal_number)
{
    (void)signal_number;
    stop_requested = 1;
}

static void install_signals(void)
{
    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, NULL);
    sigaction(SIGTERM, &action, NULL);
    action.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &action, NULL);
}

/* mkdir -p of the directory part of path. */
static int make_parent_directories(const char *path)
{
    char buffer[OPTIONS_PATH_MAX];
    char *p;
    snprintf(buffer, sizeof buffer, "%s", path);
    for (p = buffer + 1; *p; ++p) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buffer, 0755) != 0 && errno != EEXIST)
            return -1;
        *p = '/';
    }
    return 0;
}

static size_t write_to_link(void *context, const uint8_t *bytes, size_t n)
{
    return transport_write((transport *)context, bytes, n);
}

static void add_ms(struct timespec *t, long ms)
{
    t->tv_nsec += ms * 1000000L;
    while (t->tv_nsec >= 1000000000L) {
        t->tv_nsec -= 1000000000L;
        t->tv_sec++;
    }
}

/* One ground-truth line: Unix time, firmware time, the true pose. The Unix time lets a
 * console match the poses with what it received; the firmware time orders them. */
static void write_truth(FILE *file, const cr_world_robot *robot, unsigned long device_ms)
{
    struct timespec wall;
    double x, y, theta;
    clock_gettime(CLOCK_REALTIME, &wall);
    cr_world_robot_pose(robot, &x, &y, &theta);
    fprintf(file, "%.3f %.3f %.4f %.4f %.5f\n", (double)wall.tv_sec + (double)wall.tv_nsec * 1e-9,
            (double)device_ms * 1e-3, x, y, theta);
    fflush(file);
}

static double seconds_between(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

int main(int argc, char **argv)
{
    robot_options options;
    char error[512];
    transport link;
    sim_world world;
    sim_config config;
    /* Large (several kB): static storage rather than the stack. */
    static cr_sim_robot robot;
    cr_world_robot *world_robot = NULL; /* with --world: the simulator's world instead of the room */
    cr_robot *firmware;
    struct timespec deadline, now;
    uint8_t buffer[512];
    FILE *truth = NULL;           /* --truth */
    unsigned long device_ms = 0;  /* firmware time, for the truth lines */
    unsigned long next_truth_ms = 0;

    if (options_parse(&options, argc, argv, error, sizeof error) != 0) {
        fprintf(stderr, "cairn-robot: %s\nTry 'cairn-robot --help'.\n", error);
        return 2;
    }
    if (options.help) {
        options_usage(stdout);
        return 0;
    }
    install_signals();
    if (make_parent_directories(options.eeprom_path) != 0) {
        fprintf(stderr, "cairn-robot: cannot create the directory of %s: %s\n", options.eeprom_path, strerror(errno));
        return 1;
    }
    if (transport_open(&link, &options, error, sizeof error) != 0) {
        fprintf(stderr, "cairn-robot: %s\n", error);
        return 1;
    }
    if (options.transport == TRANSPORT_PTY) {
        printf("PTY %s\n", link.slave_path);
        fflush(stdout);
    }

    sim_world_init_room(&world);
    sim_config_defaults(&config);
    config.seed = options.seed;
    config.left_wheel_error = options.wheel_error;
    config.right_wheel_error = -options.wheel_error;
    config.sensors = options.sensors;
    if (options.world_path) {
        world_robot = cr_world_robot_create(options.world_path, options.landmarks_path,
                                            options.pose_given ? options.pose : NULL, &config, (uint8_t)options.id,
                                            options.eeprom_path, write_to_link, &link, error, sizeof error);
        if (!world_robot) {
            fprintf(stderr, "cairn-robot: %s\n", error);
            transport_close(&link);
            return 1;
        }
        firmware = cr_world_robot_firmware(world_robot);
        if (options.truth_path) {
            if (make_parent_directories(options.truth_path) != 0 || !(truth = fopen(options.truth_path, "w"))) {
                fprintf(stderr, "cairn-robot: cannot write the ground truth to %s: %s\n", options.truth_path, strerror(errno));
                cr_world_robot_destroy(world_robot);
                transport_close(&link);
                return 1;
            }
        }
    } else {
        if (options.pose_given) {
            config.start_x = options.pose[0];
            config.start_y = options.pose[1];
            config.start_theta = options.pose[2];
        }
        if (cr_sim_robot_init(&robot, &world, &config, (uint8_t)options.id, options.eeprom_path, write_to_link, &link) != 0) {
            fprintf(stderr, "cairn-robot: unusable EEPROM path %s\n", options.eeprom_path);
            transport_close(&link);
            return 1;
        }
        firmware = &robot.firmware;
    }
    if (firmware->eeprom_status > 0)
        fprintf(stderr, "cairn-robot: %s was corrupt; defaults loaded\n", options.eeprom_path);

    /* Absolute deadlines: a slow tick delays the next one, but no drift accumulates. */
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    while (!stop_requested) {
        size_t n;
        while ((n = transport_read(&link, buffer, sizeof buffer)) > 0) {
            if (world_robot)
                cr_world_robot_receive(world_robot, buffer, n);
            else
                cr_sim_robot_receive(&robot, buffer, n);
        }
        if (truth && device_ms >= next_truth_ms) {
            write_truth(truth, world_robot, device_ms);
            next_truth_ms += 100;
        }
        if (world_robot) {
            device_ms += cr_world_robot_tick_ms(world_robot);
            cr_world_robot_step(world_robot);
        } else {
            cr_sim_robot_step(&robot);
        }

        add_ms(&deadline, world_robot ? cr_world_robot_tick_ms(world_robot) : cr_sim_robot_tick_ms(&robot));
        clock_gettime(CLOCK_MONOTONIC, &now);
        if (seconds_between(&deadline, &now) > 1.0)
            deadline = now; /* suspended or stalled: resynchronise instead of racing */
        while (!stop_requested && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, NULL) == EINTR) {
        }
    }
    transport_close(&link);
    if (truth)
        fclose(truth);
    cr_world_robot_destroy(world_robot);
    return 0;
}
