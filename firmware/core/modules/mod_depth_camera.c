#include "mod_depth_camera.h"

#include <string.h>

#include "../cr_robot.h"

CR_FITTED_WITH(depth_cloud)

/* 40 x 30 points of a 58 x 45 degree camera out to 4 m: 1200 points, 30 fragments,
 * 7.6 kB per cloud, so one cloud a second fits a 115200 baud radio next to the laser. */
static const cr_depth_camera_settings defaults = {40u, 30u, 5800u, 4500u, 4000u};
static const cr_general_settings default_general = {1, 50, 1, 50}; /* one cloud a second with a 20 ms tick */

uint8_t cr_depth_camera_fragment_count(uint16_t n) {
  if (n == 0) return 1;
  return (uint8_t)((n + CR_DEPTH_POINTS_PER_FRAGMENT - 1u) / CR_DEPTH_POINTS_PER_FRAGMENT);
}

static int streaming(const cr_depth_camera *c) { return c->next_fragment < c->fragment_count; }

/* A capture waits while a cloud is in flight: its fragments must all come from one cloud. */
static void acquire(cr_robot *robot) {
  cr_depth_camera *c = &robot->depth_camera;
  cr_depth_request request;
  uint16_t count = 0;
  if (streaming(c)) return;
  request.width = c->settings.width;
  request.height = c->settings.height;
  request.hfov_cdeg = c->settings.hfov_cdeg;
  request.vfov_cdeg = c->settings.vfov_cdeg;
  request.max_range_mm = c->settings.max_range_mm;
  if (!cr_robot_poll_result(robot, CR_MOD_DEPTH_CAMERA, robot->hal.depth_cloud(robot->hal.user, &request, c->cloud, &count), 0))
    return;
  c->cloud_count = count > CR_DEPTH_MAX_POINTS ? (uint16_t)CR_DEPTH_MAX_POINTS : count;
  c->cloud_time_ms = robot->hal.now_ms(robot->hal.user);
  c->cloud_id++;
  c->has_cloud = 1;
}

/* Queues the next fragments while the report queue has room for a whole one, at most
 * CR_DEPTH_FRAGMENTS_PER_TICK; the rest go next tick, so other modules' reports (and
 * command replies) are never starved and nothing is dropped for a full queue. */
static void flush(cr_robot *robot) {
  cr_depth_camera *c = &robot->depth_camera;
  uint8_t sent = 0;
  while (streaming(c) && sent < CR_DEPTH_FRAGMENTS_PER_TICK) {
    uint16_t first = (uint16_t)(c->next_fragment * CR_DEPTH_POINTS_PER_FRAGMENT);
    uint16_t n = (uint16_t)(c->cloud_count > first ? (uint16_t)(c->cloud_count - first) : 0u);
    uint16_t payload;
    if (n > CR_DEPTH_POINTS_PER_FRAGMENT) n = CR_DEPTH_POINTS_PER_FRAGMENT;
    payload = (uint16_t)(CR_DEPTH_FRAGMENT_HEADER + 6u * n);
    if (cr_record_queue_free(&robot->reports) < 2u + CR_FRAME_OVERHEAD + payload) return;
    c->data.time_ms = c->cloud_time_ms;
    c->data.cloud_id = c->cloud_id;
    c->data.fragment = c->next_fragment;
    c->data.fragment_count = c->fragment_count;
    c->data.first_index = first;
    c->data.point_count = n;
    memcpy(c->data.point, c->cloud + first, (size_t)n * sizeof c->cloud[0]);
    cr_robot_send_layout(robot, (uint8_t)(CR_PT_MODULE_DATA_BASE + CR_MOD_DEPTH_CAMERA), &cr_depth_camera_data_layout, &c->data);
    c->next_fragment++;
    sent++;
    if (!streaming(c)) c->clouds_sent++;
  }
}

/* A data report (periodic or GetModuleData) starts streaming the latest cloud; while
 * one is in flight that stream is the report. */
static void send_data(cr_robot *robot) {
  cr_depth_camera *c = &robot->depth_camera;
  if (streaming(c)) return;
  if (!c->has_cloud && robot->hal.depth_cloud) acquire(robot);
  if (!c->has_cloud) return;
  c->fragment_count = cr_depth_camera_fragment_count(c->cloud_count);
  c->next_fragment = 0;
  flush(robot);
}

static int check_settings(const cr_robot *robot, const void *settings) {
  const cr_depth_camera_settings *s = (const cr_depth_camera_settings *)settings;
  (void)robot;
  return (uint32_t)s->width * s->height <= CR_DEPTH_MAX_POINTS;
}

static void settings_changed(cr_robot *robot) {
  cr_depth_camera *c = &robot->depth_camera;
  c->has_cloud = 0; /* the old cloud has the old geometry */
  c->next_fragment = c->fragment_count = 0;
}

const cr_module_info cr_module_depth_camera = {
    CR_MODULE_COMMON(CR_MOD_DEPTH_CAMERA, depth_camera),
    .fitted = fitted,
    .acquire = acquire,
    .send_data = send_data,
    .flush = flush,
    .check_settings = check_settings,
    .settings_changed = settings_changed,
};
