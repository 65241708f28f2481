// The streaming EKF's state as JSON (see mova/orientation/ekf_json.hpp): the one place its keys
// live.

#include "mova/orientation/ekf_json.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

#include "../core/json_arrays.hpp"
#include "mova/core/error.hpp"

namespace mova::orientation {

namespace {

using State = OrientationEkf<double>::State;
using detail::json_array;

constexpr int kStateVersion = 1;

nlohmann::json quat_json(const Quat<double>& q) {
  return nlohmann::json::array({q.w(), q.x(), q.y(), q.z()});
}

// Reads members of one JSON object, naming the member (with its parent's prefix) when one is
// missing or malformed.
class MemberReader {
 public:
  MemberReader(const nlohmann::json& object, std::string prefix, const std::string& source)
      : object_(object), prefix_(std::move(prefix)), source_(source) {
    if (!object_.is_object()) fail("", "is not a JSON object");
  }

  [[nodiscard]] const nlohmann::json& member(const std::string& name) const {
    const auto it = object_.find(name);
    if (it == object_.end()) fail(name, "is missing");
    return *it;
  }

  [[nodiscard]] double number(const std::string& name) const {
    const nlohmann::json& v = member(name);
    if (!v.is_number()) fail(name, "is not a number (got " + v.dump() + ")");
    return v.get<double>();
  }

  [[nodiscard]] bool boolean(const std::string& name) const {
    const nlohmann::json& v = member(name);
    if (!v.is_boolean()) fail(name, "is not true or false (got " + v.dump() + ")");
    return v.get<bool>();
  }

  /// A flat array of `n` numbers.
  [[nodiscard]] Eigen::VectorXd numbers(const std::string& name, Eigen::Index n) const {
    return numbers_of(member(name), name, n);
  }

  template <int N>
  [[nodiscard]] Eigen::Matrix<double, N, 1> vector(const std::string& name) const {
    return numbers(name, N);
  }

  [[nodiscard]] Quat<double> quaternion(const std::string& name) const {
    const Eigen::VectorXd wxyz = numbers(name, 4);
    return Quat<double>(wxyz(0), wxyz(1), wxyz(2), wxyz(3));
  }

  /// Six rows of six numbers.
  [[nodiscard]] Eigen::Matrix<double, 6, 6> matrix6(const std::string& name) const {
    const nlohmann::json& rows = member(name);
    if (!rows.is_array() || rows.size() != 6) fail(name, "is not an array of 6 rows");
    Eigen::Matrix<double, 6, 6> m;
    for (int i = 0; i < 6; ++i) {
      m.row(i) =
          numbers_of(rows[static_cast<std::size_t>(i)], name + "[" + std::to_string(i) + "]", 6)
              .transpose();
    }
    return m;
  }

  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    const std::string full = prefix_ + name;
    throw InputError(
        "the orientation EKF state" + (full.empty() ? std::string() : "'s member '" + full + "'") +
            " " + what,
        Location{source_, std::nullopt, std::nullopt, {}, std::nullopt},
        "give the state as orientation::to_json (Python: OrientationEkf.State) writes it");
  }

 private:
  [[nodiscard]] Eigen::VectorXd numbers_of(const nlohmann::json& v, const std::string& name,
                                           Eigen::Index n) const {
    if (!v.is_array() || v.size() != static_cast<std::size_t>(n)) {
      fail(name, "is not an array of " + std::to_string(n) + " numbers (got " + v.dump() + ")");
    }
    Eigen::VectorXd out(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const nlohmann::json& x = v[static_cast<std::size_t>(i)];
      if (!x.is_number()) {
        fail(name, "has a non-number at index " + std::to_string(i) + " (got " + x.dump() + ")");
      }
      out(i) = x.get<double>();
    }
    return out;
  }

  const nlohmann::json& object_;
  std::string prefix_;
  const std::string& source_;
};

}  // namespace

nlohmann::json to_json(const State& s) {
  nlohmann::json out;
  out["version"] = kStateVersion;
  out["q_ns"] = quat_json(s.q_ns);
  out["gyr_bias"] = json_array(s.gyr_bias);
  out["covariance"] = json_array(s.covariance);
  out["mag_reference"] = {{"field_n", json_array(s.mag_reference.field_n)},
                          {"norm_uT", s.mag_reference.norm_uT},
                          {"dip_rad", s.mag_reference.dip_rad}};
  out["q_is"] = quat_json(s.q_is);
  out["acc_lp_z1"] = json_array(s.acc_lp_z1);
  out["acc_lp_z2"] = json_array(s.acc_lp_z2);
  out["acc_lp"] = json_array(s.acc_lp);
  out["lp_dt_s"] = s.lp_dt_s;
  out["lp_seed_pending"] = s.lp_seed_pending;
  out["lp_b"] = json_array(s.lp_b);
  out["lp_a"] = json_array(s.lp_a);
  out["gyr_previous"] = json_array(s.gyr_previous);
  out["gyr_previous_valid"] = s.gyr_previous_valid;
  out["rest_gyr_lp"] = json_array(s.rest_gyr_lp);
  out["rest_acc_lp"] = json_array(s.rest_acc_lp);
  out["rest_time_s"] = s.rest_time_s;
  out["rest_filters_started"] = s.rest_filters_started;
  out["rate2_rad2_s2"] = s.rate2_rad2_s2;
  out["mag_undisturbed_s"] = s.mag_undisturbed_s;
  out["mag_candidate_norm"] = s.mag_candidate_norm;
  out["mag_candidate_dip"] = s.mag_candidate_dip;
  out["mag_candidate_s"] = s.mag_candidate_s;
  return out;
}

State ekf_state_from_json(const nlohmann::json& json, const std::string& source) {
  const MemberReader r(json, "", source);
  const nlohmann::json& version = r.member("version");
  if (version != kStateVersion) {
    r.fail("version",
           "is " + version.dump() + "; this mova reads version " + std::to_string(kStateVersion));
  }
  State s;
  s.q_ns = r.quaternion("q_ns");
  s.gyr_bias = r.vector<3>("gyr_bias");
  s.covariance = r.matrix6("covariance");
  const MemberReader m(r.member("mag_reference"), "mag_reference.", source);
  s.mag_reference.field_n = m.vector<3>("field_n");
  s.mag_reference.norm_uT = m.number("norm_uT");
  s.mag_reference.dip_rad = m.number("dip_rad");
  s.q_is = r.quaternion("q_is");
  s.acc_lp_z1 = r.vector<3>("acc_lp_z1");
  s.acc_lp_z2 = r.vector<3>("acc_lp_z2");
  s.acc_lp = r.vector<3>("acc_lp");
  s.lp_dt_s = r.number("lp_dt_s");
  s.lp_seed_pending = r.boolean("lp_seed_pending");
  s.lp_b = r.vector<3>("lp_b");
  s.lp_a = r.vector<2>("lp_a");
  s.gyr_previous = r.vector<3>("gyr_previous");
  s.gyr_previous_valid = r.boolean("gyr_previous_valid");
  s.rest_gyr_lp = r.vector<3>("rest_gyr_lp");
  s.rest_acc_lp = r.vector<3>("rest_acc_lp");
  s.rest_time_s = r.number("rest_time_s");
  s.rest_filters_started = r.boolean("rest_filters_started");
  s.rate2_rad2_s2 = r.number("rate2_rad2_s2");
  s.mag_undisturbed_s = r.number("mag_undisturbed_s");
  s.mag_candidate_norm = r.number("mag_candidate_norm");
  s.mag_candidate_dip = r.number("mag_candidate_dip");
  s.mag_candidate_s = r.number("mag_candidate_s");
  return s;
}

}  // namespace mova::orientation
