#pragma once
/// @file
/// @brief How well a model's response matches the measurements, as JSON: the "validation" block
///        of `mova identify --json` and the metrics of `mova torque --json`
///        (docs/identification.md, docs/balance.md), written in one place for every front-end.

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "mova/sysid/metrics.hpp"
#include "mova/sysid/model.hpp"

namespace mova::sysid {

/// @brief "rmse" (7.8) and "fit" (7.9, in %), one number per column; null where a metric is
///        undefined (the FIT of a column that does not vary, an estimate that is not finite).
[[nodiscard]] nlohmann::json to_json(const FitMetrics& fit);

/// @brief A free run or one-step prediction scored against the measured output: "samples"
///        (rows of `measured`), "init", "clamped", "diverged_at" (null when the response stayed
///        finite) and "rmse", "fit" as to_json(FitMetrics) over rows [init, N), both null when
///        the response diverged.
/// @param measured N × ny, the output the response was computed from
/// @throws InputError when `measured` and the response differ in size or have no row after init
[[nodiscard]] nlohmann::json to_json(const ModelResponse& response,
                                     const Eigen::Ref<const Eigen::MatrixXd>& measured);

/// @brief The free run (7.6)–(7.9) and the one-step prediction of one model on validation data:
///        to_json(free_run, measured) plus "one_step_rmse", "one_step_fit" (over rows
///        [init, N); null where undefined) and "one_step_clamped". Which file and rows the data
///        came from is the front-end's to add.
/// @throws InputError as to_json(ModelResponse, measured), for either response
[[nodiscard]] nlohmann::json validation_to_json(const ModelResponse& free_run,
                                                const ModelResponse& one_step,
                                                const Eigen::Ref<const Eigen::MatrixXd>& measured);

}  // namespace mova::sysid
