/* Compile-time sizes of the Cairn firmware. Everything is statically allocated, so
 * these numbers fix the RAM a robot needs; override them with -D for a smaller MCU. */
#ifndef CR_CONFIG_H
#define CR_CONFIG_H

#define CR_FIRMWARE_VERSION                                                                                                  \
  0x0103u /* major * 256 + minor; 1.1: range_bearing (16), BootUp module_mask u32; 1.2: acquisition time in laser, depth and \
             landmark reports (layout version 2); 1.3: vision_heading (17), same layout version */
#define CR_ROBOT_CLASS_GROUND 0u

/* Bytes of the report queue (frames are stored back to back with a 2-byte length). */
#ifndef CR_REPORT_QUEUE_BYTES
#define CR_REPORT_QUEUE_BYTES 2048u
#endif
/* Bytes of the command queue between the receiver and the processing phase. */
#ifndef CR_COMMAND_QUEUE_BYTES
#define CR_COMMAND_QUEUE_BYTES 1024u
#endif
/* Waypoints the navigation module holds (a Waypoints packet carries at most 25). */
#ifndef CR_MAX_WAYPOINTS
#define CR_MAX_WAYPOINTS 64u
#endif
/* Ranges of one laser scan (fov / resolution + 1), e.g. 360 degrees at 0.5. */
#ifndef CR_LASER_MAX_RANGES
#define CR_LASER_MAX_RANGES 721u
#endif
/* Points of one depth cloud (width * height of the down-sampled image): 6 bytes each. */
#ifndef CR_DEPTH_MAX_POINTS
#define CR_DEPTH_MAX_POINTS 1200u
#endif
/* Depth fragments queued per tick at most, so a cloud never crowds out other reports. */
#ifndef CR_DEPTH_FRAGMENTS_PER_TICK
#define CR_DEPTH_FRAGMENTS_PER_TICK 2u
#endif
/* Landmarks one range-bearing report carries (8 bytes each); more in view are cut. */
#ifndef CR_MAX_LANDMARKS
#define CR_MAX_LANDMARKS 24u
#endif
#define CR_MAX_RANGE_SENSORS 16u
#define CR_MAX_BUMPERS 8u

/* Inter-byte gap after which the receiver abandons an incomplete frame. A frame's bytes
 * arrive back to back (about 1 ms a byte at 9600 baud); a USB-serial adapter's latency
 * timer holds bytes for at most 16 ms, and the robot notices the gap in its tick (20 ms
 * by default), so a gap inside a frame measures below 16 + 20 = 36 ms. With 40 ms a Stop
 * sent after a stray header is taken at most 40 + 20 = 60 ms after its last byte: within
 * the 100 ms a Stop may take. */
#ifndef CR_FRAMER_GAP_MS
#define CR_FRAMER_GAP_MS 40u
#endif

/* A velocity command holds this long; then the robot stops (manual) or navigation
 * takes over again (semi-autonomous). */
#define CR_VELOCITY_TIMEOUT_MS 1000u
/* Speed of sound the firmware uses for obstacle avoidance; the coordinator converts
 * the reported echo times with its own setting. */
#define CR_SPEED_OF_SOUND_M_S 343.0f
/* A failing sensor is reported when it starts failing and then every this many polls,
 * so a dead sensor cannot flood the report queue. */
#define CR_POLL_FAILURE_REPEAT 50u

#endif
