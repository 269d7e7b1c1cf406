/* Depth camera: a down-sampled point cloud per acquisition (an embedded PC's depth
 * camera, SPEC §1), reported as fragments like the laser's (docs/protocol.md). A cloud is
 * far larger than the report queue, so it is streamed: a few fragments per tick while the
 * queue has room, and no new capture until the cloud in flight is out. */
#ifndef MOD_DEPTH_CAMERA_H
#define MOD_DEPTH_CAMERA_H

#include "../cr_config.h"
#include "../cr_module.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CR_DEPTH_FRAGMENT_HEADER 10u
#define CR_DEPTH_POINTS_PER_FRAGMENT 40u /* (253 - 10) / 6 */

typedef struct cr_depth_camera_settings {
  uint8_t width;  /* points across the down-sampled image */
  uint8_t height; /* points down it */
  uint16_t hfov_cdeg;
  uint16_t vfov_cdeg;
  uint16_t max_range_mm;
} cr_depth_camera_settings;

/* One fragment, the payload of a DepthCameraData report. */
typedef struct cr_depth_camera_data {
  uint32_t time_ms; /* robot clock at capture */
  uint16_t cloud_id;
  uint8_t fragment;
  uint8_t fragment_count;
  uint16_t first_index;
  uint16_t point_count; /* not on the wire: the points fill the rest of the payload */
  cr_depth_point point[CR_DEPTH_POINTS_PER_FRAGMENT];
} cr_depth_camera_data;

typedef struct cr_depth_camera {
  cr_depth_camera_settings settings;
  cr_depth_camera_data data;
  cr_depth_point cloud[CR_DEPTH_MAX_POINTS];
  uint16_t cloud_count; /* points in cloud (pixels without a return are left out) */
  uint16_t cloud_id;
  uint32_t cloud_time_ms; /* when cloud was taken */
  uint8_t has_cloud;
  uint8_t next_fragment;  /* of the cloud being streamed */
  uint8_t fragment_count; /* of the cloud being streamed; next_fragment == it: idle */
  uint32_t clouds_sent;   /* completely queued, for the tests and the host's statistics */
} cr_depth_camera;

extern const cr_module_info cr_module_depth_camera;

/* Fragments a cloud of n points takes (at least one: an empty cloud is still reported). */
uint8_t cr_depth_camera_fragment_count(uint16_t n);

#ifdef __cplusplus
}
#endif
#endif
