/* heliest firmware interface: a C API around the estimator, as flight code on a Cortex-M4F calls it.
 * One init (which picks the filter mode), then one step per IMU sample (100 Hz); the slower sensors
 * ride along when they have a sample. Units: rad, m, m/s, s; NED navigation frame. */
#ifndef HELIEST_FIRMWARE_H
#define HELIEST_FIRMWARE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uint64_t time_us;         /* time of validity of this IMU sample (end of its interval) */
  float delta_theta[3];     /* rad, body: gyro increment over dt */
  float delta_velocity[3];  /* m/s, body: accelerometer increment over dt */
  float dt;                 /* s */
  uint8_t has_inclinometers, has_compass, has_gps;
  float roll, pitch;        /* rad */
  float yaw;                /* rad */
  /* The fix's time of validity, with has_gps: a receiver's fix arrives late, up to the estimator's
   * max_latency_us (300 ms) after it, and is fused at that time; 0 = time_us (a fix on time). */
  uint64_t gps_time_us;
  float gps_ned[3];         /* m, local NED about the origin */
  /* The fix's velocity, with has_gps: fused by either mode (the coupled one needs it to observe its
   * attitude and biases well); 0 = the fix has none. */
  uint8_t has_gps_velocity;
  float gps_velocity_ned[3];  /* m/s */
  float gps_velocity_sigma;   /* m/s, 1-sigma per axis (> 0 when has_gps_velocity) */
} heliest_fw_input;

/* The estimator's filter mode (heliest::FilterMode). */
enum { HELIEST_FW_DECOUPLED = 0, HELIEST_FW_COUPLED = 1 };

typedef struct {
  float quaternion[4];  /* JPL, [q1 q2 q3 q4], scalar last */
  float position[3];    /* m NED */
  float velocity[3];    /* m/s NED */
  uint32_t flags;       /* heliest::EstimatorFlag bits */
  uint8_t mode;         /* heliest::EstimatorMode */
  uint8_t status;       /* outcome of this step's IMU sample (heliest::Status), 0 = ok */
} heliest_fw_output;

/* Starts the estimator in the decoupled mode at a known attitude and position; returns 0 on success,
 * a heliest::Status otherwise. */
uint8_t heliest_fw_init(const float quaternion[4], const float position[3]);
/* The same in either mode; the coupled mode's navigation frame has its origin at geodetic latitude
 * (rad) and ellipsoidal height (m), for its gravity and Earth rate. A firmware built without the
 * coupled mode (HELIEST_NO_COUPLED) refuses it (heliest::Status::bad_noise). */
uint8_t heliest_fw_init_mode(const float quaternion[4], const float position[3], uint8_t mode, float latitude,
                             float height);
/* One IMU step with whatever else arrived; never blocks, never allocates. */
void heliest_fw_step(const heliest_fw_input* in, heliest_fw_output* out);

#ifdef __cplusplus
}
#endif

#endif
