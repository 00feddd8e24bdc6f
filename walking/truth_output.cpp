#include <stride/walking/truth_output.hpp>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include <stride/robot/biped.hpp>
#include <stride/walking/csv_file.hpp>
#include <stride/walking/json_number.hpp>

namespace stride::walking {

namespace {

const char* contact_name(robot::FootContact c) {
  switch (c) {
    case robot::FootContact::None: return "air";
    case robot::FootContact::Sole: return "sole";
    case robot::FootContact::Toe: return "toe";
  }
  return "?";
}

std::string header() {
  std::string h =
      "t,reachable,contact_l,contact_r,cop_x,cop_y,cop_plan_x,cop_plan_y,cop_bodies_x,cop_bodies_y,"
      "com_x,com_y,com_z,force_x,force_y,force_z,force_l_z,force_r_z,margin,supported";
  for (const char* side : {"l", "r"})
    for (const std::string_view joint : robot::kLegJointNames) h += ",tau_" + std::string(joint) + "_" + side;
  return h + ",tau_toe_l,tau_toe_r";
}

}  // namespace

void write_truth_csv(const std::filesystem::path& file, const MultibodyTruth& truth) {
  CsvFile csv(file, header(), 10);
  for (const TruthSample& s : truth.samples) {
    std::ostream& o = csv.row();
    o << s.t << ',' << (s.reachable ? 1 : 0) << ',' << contact_name(s.contacts[0]) << ','
      << contact_name(s.contacts[1]);
    for (const Eigen::Vector2d* v : {&s.cop, &s.cop_plan, &s.cop_bodies}) o << ',' << v->x() << ',' << v->y();
    o << ',' << s.com.x() << ',' << s.com.y() << ',' << s.com.z() << ',' << s.force.x() << ',' << s.force.y() << ','
      << s.force.z() << ',' << s.feet[0].force.z() << ',' << s.feet[1].force.z() << ',' << s.margin << ','
      << (s.supported ? 1 : 0);
    for (int j = 0; j < robot::kActuatedJoints; ++j) o << ',' << s.torques(j);
    csv.end_row();
  }
  csv.close();
}

nlohmann::json truth_summary_json(const TruthSummary& s) {
  return {{"samples", s.samples},
          {"unreachable_samples", s.unreachable_samples},
          {"unsupported_samples", s.unsupported_samples},
          {"torque_squared", json_number(s.torque_squared)},
          {"joint_work_j", json_number(s.joint_work)},
          {"cop_error_mean_m", json_number(s.cop_error_mean)},
          {"cop_error_max_m", json_number(s.cop_error_max)},
          {"cop_formula_error_max_m", json_number(s.cop_formula_error_max)},
          {"com_error_max_m", json_number(s.com_error_max)},
          {"min_margin_m", json_number(s.min_margin)},
          {"max_torque_nm", json_number(s.max_torque)},
          {"root_residual_max", json_number(s.root_residual_max)}};
}

}  // namespace stride::walking
