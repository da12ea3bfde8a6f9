#include "heliest_sim/csv.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "heliest_sim/estimator_observer.hpp"
#include "io/estimate_csv.hpp"

namespace heliest_sim {
namespace {

using heliest::io::detail::put;  // ",%.9g"
void put(std::string& s, const Vec3& v) {
  put(s, v.x());
  put(s, v.y());
  put(s, v.z());
}
void blank(std::string& s, int n) { s.append(static_cast<std::size_t>(n), ','); }

void put(std::string& s, const heliest::Quaternion<double>& q) {
  for (int i = 0; i < 4; ++i) put(s, q.coeffs()(i));
}

std::string columns(const char* prefix, std::initializer_list<const char*> names) {
  std::string h;
  for (const char* f : names) h += std::string(",") + prefix + f;
  return h;
}

// Dead reckoning's view: attitude, position, velocity and its quaternion.
constexpr std::initializer_list<const char*> kObserved = {
    "phi[rad]", "theta[rad]", "psi[rad]", "north[m]", "east[m]", "down[m]", "vn[m/s]", "ve[m/s]", "vd[m/s]"};
constexpr std::initializer_list<const char*> kQuaternion = {"q1", "q2", "q3", "q4"};

void put_observed(std::string& s, const std::optional<ObservedState>& o) {
  if (!o) return blank(s, static_cast<int>(kObserved.size()));
  put(s, o->attitude.phi);
  put(s, o->attitude.theta);
  put(s, o->attitude.psi);
  put(s, o->p_n);
  put(s, o->v_n);
}

}  // namespace

std::string timeseries_header() {
  return "t[s],north[m],east[m],down[m],vn[m/s],ve[m/s],vd[m/s],phi[rad],theta[rad],psi[rad],"
         "p[rad/s],q[rad/s],r[rad/s],q1,q2,q3,q4,bias_p[rad/s],bias_q[rad/s],bias_r[rad/s],"
         "theta_0[rad],theta_1s[rad],theta_1c[rad],theta_0t[rad],"
         "theta_ref[rad],phi_ref[rad],psi_ref[rad],h_ref[m],"
         "gyro_p[rad/s],gyro_q[rad/s],gyro_r[rad/s],accel_x[m/s^2],accel_y[m/s^2],accel_z[m/s^2],"
         "dtheta_x[rad],dtheta_y[rad],dtheta_z[rad],dv_x[m/s],dv_y[m/s],dv_z[m/s],"
         "incl_roll[rad],incl_pitch[rad],compass_yaw[rad],meas_q1,meas_q2,meas_q3,meas_q4,"
         "gps_t_valid[s],gps_north[m],gps_east[m],gps_down[m]" +
         heliest::io::estimate_columns("est_") + columns("dr_", kObserved) + columns("dr_", kQuaternion) + "\n";
}

std::string timeseries_row(const StepRecord& r) {
  std::string s;
  s.reserve(2048);  // a row is some 1200 characters
  heliest::io::detail::append_number(s, r.t);
  put(s, r.truth.p_n);
  put(s, r.v_n);
  put(s, r.attitude.phi);
  put(s, r.attitude.theta);
  put(s, r.attitude.psi);
  put(s, r.truth.w_b);
  put(s, jpl_quaternion(r.truth.q_nb));
  put(s, r.gyro_bias);
  for (int i = 0; i < 4; ++i) put(s, r.controls(i));
  for (int i = 0; i < 4; ++i) put(s, r.reference.y(i));
  if (r.imu) {
    put(s, r.imu->rate());
    put(s, r.imu->specific_force());
    put(s, r.imu->delta_theta);
    put(s, r.imu->delta_velocity);
  } else {
    blank(s, 12);
  }
  if (r.inclinometer) {
    put(s, r.inclinometer->roll);
    put(s, r.inclinometer->pitch);
  } else {
    blank(s, 2);
  }
  if (r.compass) put(s, r.compass->yaw); else blank(s, 1);
  // The attitude the raw sensors give: inclinometer roll and pitch with compass yaw.
  if (r.inclinometer && r.compass) {
    put(s, heliest::quaternion_from_euler(
               heliest::Euler<double>{r.inclinometer->roll, r.inclinometer->pitch, r.compass->yaw}).canonical());
  } else {
    blank(s, 4);
  }
  if (r.gps) {
    put(s, r.gps->t_valid);
    put(s, r.gps->position);
  } else {
    blank(s, 4);
  }
  // The library's estimate in the one estimate schema (io/estimate_csv.hpp), while it gives one.
  if (r.estimate && r.library) heliest::io::append_estimate_fields(s, *r.library);
  else heliest::io::append_no_estimate(s);
  put_observed(s, r.dead_reckoning);
  if (r.dead_reckoning && r.library) put(s, r.library->dr_attitude); else blank(s, 4);
  s += '\n';
  return s;
}

std::string samples_header() {
  return "sensor,t_valid[s],t_arrival[s],interval[s],dtheta_x[rad],dtheta_y[rad],dtheta_z[rad],dv_x[m/s],"
         "dv_y[m/s],dv_z[m/s],roll[rad],pitch[rad],yaw[rad],north[m],east[m],down[m],v_north[m/s],v_east[m/s],"
         "v_down[m/s],sd_velocity[m/s]\n";
}

std::string samples_row(const SensorSample& sample) {
  std::string s;
  std::visit([&](const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, ImuSample>) s = "imu";
    if constexpr (std::is_same_v<T, InclinometerSample>) s = "inclinometer";
    if constexpr (std::is_same_v<T, CompassSample>) s = "compass";
    if constexpr (std::is_same_v<T, GpsSample>) s = "gps";
    put(s, v.t_valid);
    put(s, v.t_arrival);
    if constexpr (std::is_same_v<T, ImuSample>) {
      put(s, v.dt);
      put(s, v.delta_theta);
      put(s, v.delta_velocity);
      blank(s, 10);
    } else if constexpr (std::is_same_v<T, InclinometerSample>) {
      blank(s, 7);
      put(s, v.roll);
      put(s, v.pitch);
      blank(s, 8);
    } else if constexpr (std::is_same_v<T, CompassSample>) {
      blank(s, 9);
      put(s, v.yaw);
      blank(s, 7);
    } else {
      blank(s, 10);
      put(s, v.position);
      if (v.velocity_sigma > 0) {
        put(s, v.velocity);
        put(s, v.velocity_sigma);
      } else {
        blank(s, 4);
      }
    }
  }, sample);
  s += '\n';
  return s;
}

}  // namespace heliest_sim
