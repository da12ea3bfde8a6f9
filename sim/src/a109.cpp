#include "heliest_sim/a109.hpp"

#include "heliest_sim/units.hpp"

namespace heliest_sim {
namespace {

using namespace units;

// Station/water line (in) to body-axis offsets from the CG (m).
double station_to_x(double fs, double fs_cg) { return -(fs - fs_cg) * kInch; }
double waterline_to_z(double wl, double wl_cg) { return -(wl - wl_cg) * kInch; }

}  // namespace

ModelParameters to_si(const A109ParametersUS& a) {
  ModelParameters m{};
  m.mass = a.weight_lb * kPoundForce / heliest::g0;
  m.ixx = a.ix * kSlugFootSquared;
  m.iyy = a.iy * kSlugFootSquared;
  m.izz = a.iz * kSlugFootSquared;
  m.ixz = a.ixz * kSlugFootSquared;

  // Rotor geometry and aerodynamics (US units in, SI out); flap data are the main rotor's only.
  auto rotor = [&](double fs, double wl, double radius_ft, int blades, double chord_ft, double lift_slope,
                   double cd0, double rpm, double twist) {
    RotorParameters r{};
    r.x = station_to_x(fs, a.cg_fs_in);
    r.z = waterline_to_z(wl, a.cg_wl_in);
    r.radius = radius_ft * kFoot;
    r.blades = blades;
    r.chord = chord_ft * kFoot;
    r.lift_slope = lift_slope;
    r.cd0 = cd0;
    r.omega = rpm * kRpm;
    r.twist = twist;
    return r;
  };
  m.main_rotor = rotor(a.mr_fs_in, a.mr_wl_in, a.mr_radius_ft, a.mr_blades, a.mr_chord_ft, a.mr_lift_slope,
                       a.mr_cd0, a.mr_rpm, a.mr_twist);
  m.main_rotor.hinge_offset = a.mr_hinge_offset_ft * kFoot;
  m.main_rotor.flap_inertia = a.mr_flap_inertia * kSlugFootSquared;
  m.main_rotor.k1 = a.mr_k1;
  m.shaft_tilt = a.mr_shaft_tilt;
  m.wake_transition_speed = a.vtrans_ft_s * kFoot;
  m.tail_rotor = rotor(a.tr_fs_in, a.tr_wl_in, a.tr_radius_ft, a.tr_blades, a.tr_chord_ft, a.tr_lift_slope,
                       a.tr_cd0, a.tr_rpm, a.tr_twist);

  m.fus_x = station_to_x(a.fus_fs_in, a.cg_fs_in);
  m.fus_y = 0.0;
  m.fus_z = waterline_to_z(a.fus_wl_in, a.cg_wl_in);
  m.fus_xuu = a.fus_xuu * kSquareFoot;
  m.fus_yvv = a.fus_yvv * kSquareFoot;
  m.fus_zww = a.fus_zww * kSquareFoot;

  m.horizontal_tail = {station_to_x(a.ht_fs_in, a.cg_fs_in), 0.0, waterline_to_z(a.ht_wl_in, a.cg_wl_in),
                       a.ht_zuu * kSquareFoot, a.ht_zuw * kSquareFoot, a.ht_zmax * kSquareFoot};
  m.fin = {station_to_x(a.vt_fs_in, a.cg_fs_in), 0.0, waterline_to_z(a.vt_wl_in, a.cg_wl_in),
           a.vt_yuu * kSquareFoot, a.vt_yuv * kSquareFoot, a.vt_ymax * kSquareFoot};

  m.limits.lower[0] = a.collective_min_deg * heliest::deg;
  m.limits.upper[0] = a.collective_max_deg * heliest::deg;
  m.limits.lower[1] = -a.long_cyclic_max_deg * heliest::deg;
  m.limits.upper[1] = a.long_cyclic_max_deg * heliest::deg;
  m.limits.lower[2] = -a.lat_cyclic_max_deg * heliest::deg;
  m.limits.upper[2] = a.lat_cyclic_max_deg * heliest::deg;
  m.limits.lower[3] = (a.pedal_offset_deg - a.pedal_max_deg) * heliest::deg;
  m.limits.upper[3] = (a.pedal_offset_deg + a.pedal_max_deg) * heliest::deg;
  return m;
}

}  // namespace heliest_sim
