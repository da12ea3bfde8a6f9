#pragma once
// Where the sensors sit on the body and how the magnetometer is calibrated: settings the raw inputs
// (accelerometer and magnetometer vectors in sensor axes, issue 12) need and the Estimator's own
// structs do not hold. Read and validated by the settings file layer ([imu], [magnetometer]);
// used by the raw inputs.
//
// Conventions: a rotation R maps sensor axes to body axes (v_body = R v_sensor; body
// front-right-down). A magnetometer reading m (gauss, sensor axes) is corrected as
// soft_iron * (m - hard_iron), then rotated to the body.

#include <Eigen/Core>

namespace heliest::io {

struct SensorFrames {
  /// IMU (gyros and accelerometers) sensor-to-body rotation, row-major as written in the file.
  Eigen::Matrix3d imu_rotation = Eigen::Matrix3d::Identity();
  /// Magnetometer sensor-to-body rotation.
  Eigen::Matrix3d magnetometer_rotation = Eigen::Matrix3d::Identity();
  /// Hard-iron offset, gauss, sensor axes (subtracted from the reading).
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();
  /// Soft-iron correction matrix (applied after the offset); an ellipsoid fit gives it symmetric
  /// positive definite.
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
};

}  // namespace heliest::io
