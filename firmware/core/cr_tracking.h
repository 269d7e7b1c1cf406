/* The aerial robot's tracking controller (issue 18; seed §5.3): holds a commanded offset
 * above a ground robot. Its inputs are the coordinator's SLAM pose of that robot (sent to
 * the aerial robot as a command) and, when the downward camera finds it, the measured
 * position of the robot in the aerial body frame — which wins, being fresher and free of
 * the aerial robot's own pose error. Output: USARSim's aerial DRIVE (body velocities,
 * climb rate, yaw rate). Pure: no state, no HAL, so the firmware and a coordinator run
 * the same code. */
#ifndef CR_TRACKING_H
#define CR_TRACKING_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  float offset_forward, offset_left; /* m: where to hover in the target's frame */
  float altitude;                    /* m above the floor */
  float k_position;                  /* 1/s: horizontal error → velocity */
  float k_altitude;                  /* 1/s */
  float k_yaw;                       /* 1/s: yaw toward the target's heading */
  float max_speed;                   /* m/s */
  float max_climb;                   /* m/s */
  float max_yaw_rate;                /* rad/s */
} cr_tracking_settings;

typedef struct {
  float target_x, target_y, target_theta; /* the coordinator's estimate, world frame */
  float target_v, target_w;               /* its forward speed and turn rate */
  float x, y, theta;                      /* the aerial robot's own estimate */
  float altitude;                         /* measured */
  int seen;                               /* the camera found the target this frame */
  float seen_x, seen_y;                   /* its position in the body frame, m */
  int seen_heading;                       /* the marker gave its heading too */
  float seen_heading_difference;          /* target heading − own, rad */
} cr_tracking_input;

typedef struct {
  float forward, lateral, climb, yaw_rate;
} cr_tracking_command;

void cr_tracking_control(const cr_tracking_settings *settings, const cr_tracking_input *in, cr_tracking_command *out);
/* Gains and limits for the simulator's quad-rotor, 3 m right above the target. */
const cr_tracking_settings *cr_tracking_defaults(void);

#ifdef __cplusplus
}
#endif
#endif
