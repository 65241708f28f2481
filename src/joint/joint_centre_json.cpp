// The joint-centre result as JSON (see mova/joint/joint_centre_json.hpp): the one place its keys
// live, written and read back.

#include "mova/joint/joint_centre_json.hpp"

#include <nlohmann/json.hpp>

#include "../core/json_arrays.hpp"
#include "mova/core/error.hpp"

namespace mova::joint {

using detail::json_array;

int other_minima(const JointResult& r) {
  int count = 0;
  for (double c : r.start_costs) count += c > 1.01 * r.cost + 1e-12 ? 1 : 0;
  return count;
}

nlohmann::json to_json(const JointResult& r) {
  nlohmann::json out;
  out["method"] = to_string(r.method);
  out["r1"] = json_array(r.r1);
  out["r2"] = json_array(r.r2);
  out["joint_in_sensor1"] = json_array(r.joint_in_sensor1());
  out["joint_in_sensor2"] = json_array(r.joint_in_sensor2());
  out["unit"] = "m";
  out["sign_convention"] = kSignConvention;
  out["cost"] = r.cost;
  out["samples_used"] = r.samples_used;
  out["excitation"] = r.excitation;
  out["excitation_sensor1"] = r.excitation1;
  out["excitation_sensor2"] = r.excitation2;
  out["condition"] = r.condition;
  out["r1_std"] = json_array(Eigen::Vector3d(r.r_std_m.head<3>()));
  out["r2_std"] = json_array(Eigen::Vector3d(r.r_std_m.tail<3>()));
  out["worst_std"] = r.worst_std_m;
  out["converged"] = r.converged;
  out["iterations"] = r.iterations;
  out["start_costs"] = r.start_costs;
  out["other_minima"] = other_minima(r);
  return out;
}

namespace {

Eigen::Vector3d vector3(const nlohmann::json& j, const char* key, const Location& where) {
  const nlohmann::json& value = j.at(key);
  if (!value.is_array() || value.size() != 3) {
    throw InputError(
        std::string("\"") + key + "\" is not a vector of 3 numbers (got " + value.dump() + ")",
        where, "give the result as joint::to_json writes it");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = value.at(i).get<double>();
  return v;
}

JointMethod method_named(const std::string& name, const Location& where) {
  for (JointMethod m : {JointMethod::kLeastSquares, JointMethod::kSumOfSquares,
                        JointMethod::kSumOfAbsolute, JointMethod::kIrls}) {
    if (to_string(m) == name) return m;
  }
  throw InputError("unknown joint-centre method '" + name + "'", where,
                   "\"method\" must be \"ls\", \"ss\", \"sa\" or \"irls\"");
}

}  // namespace

JointResult joint_result_from_json(const nlohmann::json& j, const std::string& source) {
  const Location where{source, std::nullopt, std::nullopt, {}, std::nullopt};
  JointResult r;
  try {
    r.method = method_named(j.at("method").get<std::string>(), where);
    r.r1 = vector3(j, "r1", where);
    r.r2 = vector3(j, "r2", where);
    r.cost = j.at("cost").get<double>();
    r.samples_used = j.at("samples_used").get<Eigen::Index>();
    r.excitation = j.at("excitation").get<double>();
    r.excitation1 = j.at("excitation_sensor1").get<double>();
    r.excitation2 = j.at("excitation_sensor2").get<double>();
    r.condition = j.at("condition").get<double>();
    r.r_std_m << vector3(j, "r1_std", where), vector3(j, "r2_std", where);
    r.worst_std_m = j.at("worst_std").get<double>();
    r.converged = j.at("converged").get<bool>();
    r.iterations = j.at("iterations").get<int>();
    r.start_costs = j.at("start_costs").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        std::string("the joint-centre result lacks a field or has a wrong type: ") + e.what(),
        where, "give the result as joint::to_json writes it");
  }
  if (!r.r1.allFinite() || !r.r2.allFinite()) {
    throw InputError("the joint-centre result's r1 or r2 is not finite", where,
                     "estimate the joint centre again");
  }
  const JointOptions limits;
  r.well_conditioned = r.condition <= limits.max_condition && r.worst_std_m <= limits.max_std_m;
  return r;
}

}  // namespace mova::joint
