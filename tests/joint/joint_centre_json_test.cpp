// joint::to_json / joint_result_from_json (mova/joint/joint_centre_json.hpp): the keys of
// `mova joint --json` (docs/joint.md), a round trip, and the errors of a bad file.

#include "mova/joint/joint_centre_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mova/core/error.hpp"

namespace mova {
namespace {

joint::JointResult example_result() {
  joint::JointResult r;
  r.method = joint::JointMethod::kIrls;
  r.r1 << 0.01, -0.2, 0.035;
  r.r2 << -0.04, 0.15, 0.002;
  r.cost = 12.5;
  r.iterations = 17;
  r.converged = true;
  r.samples_used = 4321;
  r.excitation = 0.8;
  r.excitation1 = 1.1;
  r.excitation2 = 0.9;
  r.condition = 42.0;
  r.r_std_m << 1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4;
  r.worst_std_m = 7e-4;
  r.well_conditioned = true;
  // 12.5 × 1.01 + 1e-12 = 12.625: two starts above it found other minima.
  r.start_costs = {12.5, 12.6, 12.7, 30.0};
  return r;
}

TEST(JointJson, KeysAsDocumented) {
  const nlohmann::json j = joint::to_json(example_result());
  for (const char* key : {"method",
                          "r1",
                          "r2",
                          "joint_in_sensor1",
                          "joint_in_sensor2",
                          "unit",
                          "sign_convention",
                          "cost",
                          "samples_used",
                          "excitation",
                          "excitation_sensor1",
                          "excitation_sensor2",
                          "condition",
                          "r1_std",
                          "r2_std",
                          "worst_std",
                          "converged",
                          "iterations",
                          "start_costs",
                          "other_minima"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 20u);
  EXPECT_EQ(j["method"], "irls");
  EXPECT_EQ(j["unit"], "m");
  EXPECT_DOUBLE_EQ(j["joint_in_sensor1"][1].get<double>(), 0.2);  // -r1
  EXPECT_DOUBLE_EQ(j["r2_std"][2].get<double>(), 6e-4);
  EXPECT_EQ(j["other_minima"].get<int>(), 2);
}

TEST(JointJson, RoundTripKeepsEveryField) {
  const joint::JointResult r = example_result();
  // Through the text, as a file would hold it.
  const joint::JointResult back =
      joint::joint_result_from_json(nlohmann::json::parse(joint::to_json(r).dump()), "joint.json");
  EXPECT_EQ(back.method, r.method);
  EXPECT_EQ(back.r1, r.r1);
  EXPECT_EQ(back.r2, r.r2);
  EXPECT_EQ(back.r_std_m, r.r_std_m);
  EXPECT_EQ(back.cost, r.cost);
  EXPECT_EQ(back.iterations, r.iterations);
  EXPECT_EQ(back.converged, r.converged);
  EXPECT_EQ(back.samples_used, r.samples_used);
  EXPECT_EQ(back.excitation, r.excitation);
  EXPECT_EQ(back.excitation1, r.excitation1);
  EXPECT_EQ(back.excitation2, r.excitation2);
  EXPECT_EQ(back.condition, r.condition);
  EXPECT_EQ(back.worst_std_m, r.worst_std_m);
  EXPECT_EQ(back.start_costs, r.start_costs);
  // Not in the file: from the default limits (0.7 mm < 5 mm, 42 < 1e6).
  EXPECT_TRUE(back.well_conditioned);
  EXPECT_EQ(joint::to_json(back), joint::to_json(r));
}

TEST(JointJson, BadFilesNameTheSourceAndTheField) {
  nlohmann::json j = joint::to_json(example_result());
  j["method"] = "newton";
  try {
    (void)joint::joint_result_from_json(j, "bad.json");
    FAIL() << "an unknown method was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("newton"), std::string::npos) << e.what();
  }
  j = joint::to_json(example_result());
  j["r1"] = {1.0, 2.0};
  EXPECT_THROW((void)joint::joint_result_from_json(j, "short.json"), InputError);
  j = joint::to_json(example_result());
  j.erase("cost");
  try {
    (void)joint::joint_result_from_json(j, "no-cost.json");
    FAIL() << "a file without cost was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cost"), std::string::npos) << e.what();
  }
  j = joint::to_json(example_result());
  j["r2"][0] = nullptr;  // what a non-finite value becomes in JSON
  EXPECT_THROW((void)joint::joint_result_from_json(j, "null.json"), InputError);
}

}  // namespace
}  // namespace mova
