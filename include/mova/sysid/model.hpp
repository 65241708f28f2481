#pragma once
/// @file
/// @brief Identified predictor models ŷ(t) = Θ φ(t) + Z γ(t) (Paper III (7.5)): training by
/// recursive LAVA over one or more records, one-step prediction, free-run simulation
/// (7.6)–(7.7), the metrics (7.8)–(7.9) and ‖Z‖₀, and JSON export and import.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "mova/sysid/lava.hpp"
#include "mova/sysid/regressors.hpp"

namespace mova::sysid {

/// @brief The model structure and how to fit it.
struct IdentificationOptions {
  ArxOrders orders;                       ///< na, nb, nk, intercept of φ (7.3)
  BasisKind basis = BasisKind::kLaplace;  ///< kNone: the ARX model
  int basis_functions = 3;                ///< M per latent variable (nγ = M^D)
  int latent_lags = 1;                    ///< see latent_dimension(), ≥ 1
  double domain_scale = 1.3;  ///< L_k = scale · max|v_k − v̄_k| over the training data, ≥ 1
  LavaOptions lava;           ///< sweeps, P(0)
  /// Called now and then during training with (samples done, samples in all); may be empty.
  std::function<void(Eigen::Index, Eigen::Index)> progress;

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief One record of identification data: the model's inputs and outputs, row by row.
struct IdentificationData {
  Eigen::MatrixXd input{};     ///< N × nx (Paper III: φ̂1, φ̂2, φ̇̂1, φ̇̂2)
  Eigen::MatrixXd output{};    ///< N × ny (Paper III: T̂1, T̂2)
  std::string source{};        ///< file name for messages ("" for data built in memory)
  Eigen::Index first_row = 0;  ///< line offset of row 0 in the file, for messages (header: 2)
  std::vector<std::string> input_names{};   ///< column names for messages and the model (optional)
  std::vector<std::string> output_names{};  ///< column names for messages and the model (optional)
};

/// @brief An identified model.
struct IdentifiedModel {
  IdentificationOptions options;          ///< the structure (progress is not kept)
  Eigen::Index inputs = 0;                ///< nx
  Eigen::Index outputs = 0;               ///< ny
  Eigen::MatrixXd theta;                  ///< ny × nφ, columns in the order of (7.3)
  Eigen::MatrixXd z;                      ///< ny × nγ
  LatentBasis basis;                      ///< γ's domain, fitted to the training data
  std::vector<std::string> input_names;   ///< for the CLI and JSON (may be empty)
  std::vector<std::string> output_names;  ///< for the CLI and JSON (may be empty)
  Eigen::Index training_samples = 0;      ///< samples LAVA saw (each record less its history)
  Eigen::Index training_clamped = 0;      ///< of them, samples with a latent variable clamped
  double phi_gram_condition = 0;  ///< condition number of Σ φφᵀ over the training data, each
                                  ///< regressor scaled to unit norm
  std::vector<std::string> warnings;  ///< e.g. nearly collinear regressors (condition > 1e13)

  [[nodiscard]] Eigen::Index nz() const { return z.size(); }  ///< latent parameters ny · nγ
  [[nodiscard]] Eigen::Index nonzero() const;                 ///< ‖Z‖₀
  [[nodiscard]] int max_lag() const { return options.orders.max_lag(); }
};

/// @brief Trains the model on the records in turn: the statistics carry over from one record to
/// the next, the regressor history does not (each record's first max_lag() samples only fill it).
/// @throws InputError for a record whose input and output have different lengths, that is not
///         longer than max_lag(), or that has a non-finite value (the record, row and column);
///         ConfigError for bad options or no input/output columns; InputError for a column
///         that is constant over the training data (no excitation). Nearly collinear
///         regressors are a warning (IdentifiedModel::warnings), not an error: the ridge of
///         P(0) keeps the prediction determined.
[[nodiscard]] IdentifiedModel identify(const std::vector<IdentificationData>& training,
                                       const IdentificationOptions& options);

/// @brief A free-run simulation or a one-step prediction.
struct ModelResponse {
  Eigen::MatrixXd output;    ///< N × ny; rows before `init` are the measured outputs
  Eigen::Index init = 0;     ///< rows taken from the measurements (left out of the metrics)
  Eigen::Index clamped = 0;  ///< samples with a latent variable outside the basis' box
  /// First sample whose simulated output was not finite (an unstable model), −1 when none;
  /// from there on the output is NaN.
  Eigen::Index diverged_at = -1;
};

/// @brief Free-run simulation (7.6)–(7.7): the first `init` outputs are the measured ones, after
/// that the model's own outputs are fed back into φ and γ; the inputs are the measured ones.
/// @param init ≥ max_lag() (the thesis: max(na, nb); the Silverbox benchmark: 50)
/// @throws InputError for mismatched sizes or columns, non-finite data, N ≤ init;
///         ConfigError for init < max_lag()
[[nodiscard]] ModelResponse simulate(const IdentifiedModel& model,
                                     const Eigen::Ref<const Eigen::MatrixXd>& input,
                                     const Eigen::Ref<const Eigen::MatrixXd>& output,
                                     Eigen::Index init);

/// @brief One-step-ahead prediction: every regressor from the measured data (rows before
/// `init` are the measured outputs). Same errors as simulate().
[[nodiscard]] ModelResponse predict(const IdentifiedModel& model,
                                    const Eigen::Ref<const Eigen::MatrixXd>& input,
                                    const Eigen::Ref<const Eigen::MatrixXd>& output,
                                    Eigen::Index init);

/// @brief The model as JSON: "config", "Theta", "Z", "nz", "nonzero", "basis", "training"
/// (docs/file-formats.md, Identified models; tools read these names, so they stay fixed).
[[nodiscard]] nlohmann::json to_json(const IdentifiedModel& model);
/// @brief The inverse of to_json(). @throws ConfigError naming a missing or malformed field
[[nodiscard]] IdentifiedModel model_from_json(const nlohmann::json& json);

}  // namespace mova::sysid
