// The raw inputs at the io boundary (src/io/raw_samples.hpp, src/io/estimator_input.hpp): the
// settings' sensor frames (rotations, hard and soft iron) applied once, to every raw kind; rates
// with dt 0; a CSV's own dt; the GPS fix with the accuracy and velocity of its time tag; bad raw
// values counted and rejected; a version 2 CSV through the message source. Oracles: vectors rotated
// and corrected by hand, times and counts derived by hand.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "can/message_source.hpp"
#include "can/sensor_csv.hpp"
#include "heliest/common/constants.hpp"
#include "heliest/estimator/estimate.hpp"
#include "io/estimator_input.hpp"

namespace heliest::test {

// Records what the boundary pushes; takes the raw samples, as the Estimator will.
struct RawRecorder {
  std::vector<ImuSample<double>> imu;
  std::vector<GpsSample<double>> gps;
  std::vector<AccelerometerSample<double>> acc;
  std::vector<MagnetometerSample<double>> mag;
  Estimate<double> e;
  bool push(const ImuSample<double>& s) { return imu.push_back(s), true; }
  bool push(const InclinometerSample<double>&) { return true; }
  bool push(const CompassSample<double>&) { return true; }
  bool push(const GpsSample<double>& s) { return gps.push_back(s), true; }
  bool push(const AccelerometerSample<double>& s) { return acc.push_back(s), true; }
  bool push(const MagnetometerSample<double>& s) { return mag.push_back(s), true; }
  const Estimate<double>& estimate() const { return e; }
};

// Without the raw pushes: the Estimator before the library side of issue 12.
struct PlainRecorder {
  std::vector<ImuSample<double>> imu;
  Estimate<double> e;
  bool push(const ImuSample<double>& s) { return imu.push_back(s), true; }
  bool push(const InclinometerSample<double>&) { return true; }
  bool push(const CompassSample<double>&) { return true; }
  bool push(const GpsSample<double>&) { return true; }
  const Estimate<double>& estimate() const { return e; }
};

}  // namespace heliest::test

// The seam: RawRecorder takes raw samples.
namespace heliest::io {
template <>
inline constexpr bool kEstimatorTakesRawSamples<test::RawRecorder> = true;
}  // namespace heliest::io

namespace heliest::test {
namespace {

// IMU mounted turned 90 deg about its z axis: sensor x is body y (right), sensor y is body -x.
// Magnetometer upside down (180 deg about x), hard iron 0.1 gauss on x, soft iron doubling x.
io::SensorFrames frames() {
  io::SensorFrames f;
  f.imu_rotation << 0, -1, 0,
                    1, 0, 0,
                    0, 0, 1;
  f.magnetometer_rotation << 1, 0, 0,
                             0, -1, 0,
                             0, 0, -1;
  f.hard_iron = Eigen::Vector3d(0.1, 0, 0);
  f.soft_iron = Eigen::Vector3d(2, 1, 1).asDiagonal();
  return f;
}

TEST(RawInputs, TheSensorFramesAreAppliedToEveryRawKind) {
  RawRecorder est;
  io::EstimatorInput in(std::nullopt, frames());
  can::ImuIncrement inc;
  inc.delta_theta[0] = 0.001, inc.delta_theta[1] = 0.002, inc.delta_theta[2] = 0.003;
  inc.delta_velocity[0] = 0.1, inc.delta_velocity[1] = 0.2, inc.delta_velocity[2] = -0.098;
  EXPECT_EQ(in.push(est, inc, 1000000, 0.004), io::InputKind::kImu);
  can::ImuRate rate;
  rate.rate[0] = 1, rate.rate[1] = 2, rate.rate[2] = 3;
  rate.specific_force[0] = 4, rate.specific_force[1] = 5, rate.specific_force[2] = -9.8;
  EXPECT_EQ(in.push(est, rate, 1004000), io::InputKind::kImu);
  can::AccelerometerVector acc;
  acc.specific_force[0] = 0.5, acc.specific_force[1] = -0.25, acc.specific_force[2] = -9.75;
  EXPECT_EQ(in.push(est, acc, 1005000), io::InputKind::kAccelerometer);
  can::MagnetometerVector mag;
  mag.field[0] = 0.35, mag.field[1] = 0.2, mag.field[2] = 0.4;
  EXPECT_EQ(in.push(est, mag, 1006000), io::InputKind::kMagnetometer);

  ASSERT_EQ(est.imu.size(), 2U);
  // v_body = R v_sensor with R's rows (0,-1,0), (1,0,0), (0,0,1): (-y, x, z).
  EXPECT_EQ(est.imu[0].delta_theta, Eigen::Vector3d(-0.002, 0.001, 0.003));
  EXPECT_EQ(est.imu[0].delta_velocity, Eigen::Vector3d(-0.2, 0.1, -0.098));
  EXPECT_EQ(est.imu[0].dt, 0.004);  // the input's own interval
  EXPECT_FALSE(est.imu[0].rates);
  EXPECT_EQ(est.imu[1].delta_theta, Eigen::Vector3d(-2, 1, 3));
  EXPECT_EQ(est.imu[1].delta_velocity, Eigen::Vector3d(-5, 4, -9.8));
  EXPECT_TRUE(est.imu[1].rates);
  EXPECT_EQ(est.imu[1].dt, 0.0);  // rates: the library takes the interval from the stamps
  EXPECT_EQ(est.imu[1].time_us, 1004000);
  ASSERT_EQ(est.acc.size(), 1U);
  EXPECT_EQ(est.acc[0].specific_force, Eigen::Vector3d(0.25, 0.5, -9.75));
  EXPECT_EQ(est.acc[0].time_us, 1005000);
  // m - h = (0.25, 0.2, 0.4); soft iron: (0.5, 0.2, 0.4); upside down: (0.5, -0.2, -0.4).
  ASSERT_EQ(est.mag.size(), 1U);
  EXPECT_NEAR((est.mag[0].field - Eigen::Vector3d(0.5, -0.2, -0.4)).norm(), 0, 1e-16);
  EXPECT_EQ(est.mag[0].time_us, 1006000);
  EXPECT_EQ(in.counts().accelerometer, 1U);
  EXPECT_EQ(in.counts().magnetometer, 1U);
  EXPECT_EQ(in.counts().raw_not_pushed, 0U);
}

TEST(RawInputs, NoMagneticFieldIsRejectedAndCounted) {
  RawRecorder est;
  io::EstimatorInput in(std::nullopt, frames());
  can::MagnetometerVector mag;
  mag.field[0] = 0.1;  // exactly the hard iron: nothing left
  EXPECT_EQ(in.push(est, mag, 1000), io::InputKind::kInvalid);
  mag.field[0] = 0.1 + 0.4e-3;  // 0.8 mgauss after the soft iron: below 1 mgauss
  EXPECT_EQ(in.push(est, mag, 2000), io::InputKind::kInvalid);
  mag.field[0] = 0.1 + 0.6e-3;  // 1.2 mgauss: weak but a field
  EXPECT_EQ(in.push(est, mag, 3000), io::InputKind::kMagnetometer);
  EXPECT_EQ(est.mag.size(), 1U);
  EXPECT_EQ(in.counts().no_magnetic_field, 2U);
  EXPECT_EQ(in.counts().magnetometer, 1U);
}

TEST(RawInputs, BeforeTheEstimatorTakesRawSamplesTheyAreConvertedAndCounted) {
  PlainRecorder est;
  io::EstimatorInput in;
  can::AccelerometerVector acc;
  can::MagnetometerVector mag;
  mag.field[0] = 0.3;
  EXPECT_EQ(in.push(est, acc, 1000), io::InputKind::kAccelerometer);
  EXPECT_EQ(in.push(est, mag, 2000), io::InputKind::kMagnetometer);
  EXPECT_EQ(in.counts().raw_not_pushed, 2U);
  EXPECT_TRUE(est.imu.empty());
}

can::GpsFix fix_at_origin() {
  can::GpsFix f;
  f.latitude = 47 * deg;
  f.longitude = 8 * deg;
  f.altitude = 400;
  f.quality = static_cast<std::uint16_t>(can::FixQuality::kStandalone);
  return f;
}

TEST(RawInputs, AFixTakesTheAccuracyAndVelocityOfItsTimeTag) {
  RawRecorder est;
  io::EstimatorInput in;
  can::GpsAccuracy acc;
  acc.horizontal = 2.5, acc.vertical = 4;
  can::GpsVelocity vel;
  vel.velocity_north = 1, vel.velocity_east = -2, vel.velocity_down = 0.5, vel.accuracy = 0.3;
  EXPECT_EQ(in.push(est, acc, 1000000), io::InputKind::kGpsExtra);
  EXPECT_EQ(in.push(est, vel, 1000000), io::InputKind::kGpsExtra);
  EXPECT_EQ(in.push(est, fix_at_origin(), 1000000), io::InputKind::kGps);
  // Accuracy of another time: not this fix's.
  EXPECT_EQ(in.push(est, acc, 1100000), io::InputKind::kGpsExtra);
  EXPECT_EQ(in.push(est, fix_at_origin(), 1200000), io::InputKind::kGps);
  // Rejected: a negative accuracy, a velocity without accuracy.
  acc.vertical = -1;
  EXPECT_EQ(in.push(est, acc, 1300000), io::InputKind::kInvalid);
  vel.accuracy = 0;
  EXPECT_EQ(in.push(est, vel, 1300000), io::InputKind::kInvalid);
  EXPECT_EQ(in.push(est, fix_at_origin(), 1300000), io::InputKind::kGps);

  ASSERT_EQ(est.gps.size(), 3U);
  EXPECT_EQ(est.gps[0].sigma, 2.5);
  EXPECT_EQ(est.gps[0].sigma_down, 4.0);
  EXPECT_EQ(est.gps[0].velocity, Eigen::Vector3d(1, -2, 0.5));
  EXPECT_EQ(est.gps[0].velocity_sigma, 0.3);
  EXPECT_EQ(est.gps[0].position.norm(), 0.0);  // the first fix is the origin
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(est.gps[i].sigma, 0.0) << i;  // the configured sigma
    EXPECT_EQ(est.gps[i].velocity_sigma, 0.0) << i;  // no velocity
  }
  EXPECT_EQ(in.counts().gps_with_accuracy, 1U);
  EXPECT_EQ(in.counts().gps_with_velocity, 1U);
  EXPECT_EQ(in.counts().gps_extras_unmatched, 1U);
  EXPECT_EQ(in.counts().invalid_accuracy, 2U);
  EXPECT_EQ(in.counts().gps, 3U);
}

// A version 2 file through open_sensor_csv and the boundary: Unix-time stamps kept exactly, dt_s
// used, the origin line offered, a gps row's accuracy and velocity on its fix.
TEST(RawInputs, AVersion2CsvReachesTheSamplesThroughTheMessageSource) {
  const std::string path = ::testing::TempDir() + "raw_inputs_" + std::to_string(getpid()) + ".csv";
  {
    std::ofstream out(path);
    out << io::kSensorCsvV2Magic << "\n# origin 47 8 400\n"
        << "time_us,kind,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,dv_y_mps,dv_z_mps,"
           "mag_x_gauss,mag_y_gauss,mag_z_gauss,lat_deg,lon_deg,alt_m,h_acc_m,v_acc_m,vn_mps,ve_mps,vd_mps,"
           "vel_acc_mps,fix_quality,satellites\n"
        << "1710773351206000,imu,0.0045,0,0,0.001,0,0,-0.044,,,,,,,,,,,,,,\n"
        << "1710773351210000,imu,0.004,0,0,0.001,0,0,-0.039,,,,,,,,,,,,,,\n"
        << "1710773351210500,magnetometer,,,,,,,,0.2,0.01,0.45,,,,,,,,,,,\n"
        << "1710773351209000,imu,0.004,0,0,0.001,0,0,-0.039,,,,,,,,,,,,,,\n"  // backwards: skipped
        << "1710773351211000,gps,,,,,,,,,,,47,8,400,2.8,4.5,0.1,0.2,0.3,0.25,1,12\n";
  }
  std::string why;
  auto src = io::open_sensor_csv(path, &why);
  ASSERT_TRUE(src) << why;
  const auto origin = src->origin_deg();
  ASSERT_TRUE(origin);
  EXPECT_EQ((*origin)[0], 47.0);
  RawRecorder est;
  io::EstimatorInput in(io::Geodetic{(*origin)[0] * deg, (*origin)[1] * deg, (*origin)[2]});
  io::Sample s;
  while (src->next(s) == io::SourceStatus::kSample) in.push(est, s.message, s.time_us, s.dt_s);
  std::remove(path.c_str());
  ASSERT_EQ(est.imu.size(), 2U);
  EXPECT_EQ(est.imu[0].time_us, 1710773351206000);
  EXPECT_EQ(est.imu[0].dt, 0.0045);
  EXPECT_EQ(est.imu[1].dt, 0.004);
  ASSERT_EQ(est.mag.size(), 1U);
  EXPECT_EQ(est.mag[0].time_us, 1710773351210500);
  ASSERT_EQ(est.gps.size(), 1U);
  EXPECT_EQ(est.gps[0].time_us, 1710773351211000);
  EXPECT_EQ(est.gps[0].sigma, 2.8);
  EXPECT_EQ(est.gps[0].sigma_down, 4.5);
  EXPECT_EQ(est.gps[0].velocity_sigma, 0.25);
  EXPECT_LT(est.gps[0].position.norm(), 1e-6);  // at the origin line's point
  const io::SourceStats& st = src->stats();
  EXPECT_EQ(st.frames_read, 4U);  // rows: 2 imu, magnetometer, gps
  EXPECT_EQ(st.malformed_lines, 1U);
  ASSERT_EQ(st.line_errors.size(), 1U);
  EXPECT_EQ(st.line_errors[0].line, 7U);
  EXPECT_NE(st.line_errors[0].message.find("column 'time_us'"), std::string::npos) << st.line_errors[0].message;
}

}  // namespace
}  // namespace heliest::test
