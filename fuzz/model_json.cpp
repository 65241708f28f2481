// Fuzz target: the identified-model loader mova::sysid::model_from_json (what `mova
// simulate-model` and Python's model_from_json call) on the input parsed as JSON; a model that
// loads is then simulated on a short record, as simulate-model would.
//
// Not valid JSON: skipped (the callers report nlohmann's parse error themselves). From there on
// model_from_json documents ConfigError for a missing or malformed field: any other exception
// escaping it is a finding.

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "mova/core/error.hpp"
#include "mova/sysid/model.hpp"

namespace {

// simulate()'s promise: the output is finite up to diverged_at (or everywhere when it is -1).
void check_simulation(const mova::sysid::IdentifiedModel& model) {
  const Eigen::Index n = model.max_lag() + 8;
  if (n > 2000 || (model.inputs + model.outputs) * n > 200000) return;  // keep each run short
  Eigen::MatrixXd input(n, model.inputs), output(n, model.outputs);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index c = 0; c < input.cols(); ++c) input(r, c) = std::sin(0.3 * r + c);
    for (Eigen::Index c = 0; c < output.cols(); ++c) output(r, c) = std::cos(0.2 * r + c);
  }
  const mova::sysid::ModelResponse response =
      mova::sysid::simulate(model, input, output, model.max_lag());
  const Eigen::Index finite_rows = response.diverged_at < 0 ? n : response.diverged_at;
  if (!response.output.topRows(finite_rows).allFinite()) {
    std::fprintf(stderr, "simulate: a non-finite output before diverged_at = %ld\n",
                 static_cast<long>(response.diverged_at));
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  mova::sysid::IdentifiedModel model;
  try {
    model = mova::sysid::model_from_json(j);
  } catch (const mova::Error& e) {
    mova::fuzz::note_refusal(e);
    return 0;  // a documented outcome: the model is refused with a message
  }
  try {
    check_simulation(model);
  } catch (const mova::Error& e) {
    mova::fuzz::note_refusal(e);
    // simulate() refuses what it documents (non-finite data, sizes): normal.
  }
  return 0;
}
