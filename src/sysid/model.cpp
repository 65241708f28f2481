#include "mova/sysid/model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova::sysid {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// Above this the least-squares part is numerically undetermined: double precision keeps about
// 16 digits, and the normal equations square the regressors' condition number.
constexpr double kMaxPhiGramCondition = 1e13;

Index latent_dimension(const IdentificationOptions& o, Index nx, Index ny) {
  if (o.basis == BasisKind::kNone) return 0;
  return sysid::latent_dimension(o.orders, o.latent_lags, nx, ny);
}

Location record(const std::string& source) {
  Location at;
  at.file = source;
  return at;
}

// "input 2 'phi1_hat_rad'", or "input 2" without names.
std::string column_label(const char* role, Index c, const std::vector<std::string>& names) {
  std::string label = std::string(role) + " " + std::to_string(c + 1);
  if (c < static_cast<Index>(names.size()))
    label += " '" + names[static_cast<std::size_t>(c)] + "'";
  return label;
}

// The first non-finite sample of a record's inputs or outputs, named by its column and line.
void require_finite(const Eigen::Ref<const MatrixXd>& m, const char* role,
                    const std::vector<std::string>& names, const std::string& source,
                    Index first_row) {
  mova::require_finite(m, role,
                       "remove or fill the sample (a gap or a sensor dropout), or use a part of "
                       "the record without it",
                       names, record(source), first_row);
}

}  // namespace

void IdentificationOptions::validate() const {
  orders.validate();
  lava.validate();
  detail::require(latent_lags >= 1,
                  "the latent lags must be >= 1" + detail::got(latent_lags) +
                      ". Fix: use 1 or more (IdentificationOptions::latent_lags)");
  detail::require(domain_scale >= 1.0 && std::isfinite(domain_scale),
                  "the basis domain scale (IdentificationOptions::domain_scale) must be >= 1 (the "
                  "box must cover the training data)" +
                      detail::got(domain_scale) + ". Fix: use 1.2 to 1.5");
  if (basis != BasisKind::kNone)
    detail::require(basis_functions >= 1,
                    "the basis needs M >= 1 functions per variable" + detail::got(basis_functions) +
                        ". Fix: use 3 (IdentificationOptions::basis_functions)");
}

Index IdentifiedModel::nonzero() const { return (z.array() != 0.0).count(); }

namespace {

// The training records' shape: every record the same columns, enough samples, finite values.
struct Shape {
  Index nx = 0;  ///< input columns
  Index ny = 0;  ///< output columns
};

Shape check_training_shape(const std::vector<IdentificationData>& training,
                           const IdentificationOptions& options) {
  if (training.empty()) throw ConfigError("no training data. Fix: give at least one record");
  const Index nx = training.front().input.cols();
  const Index ny = training.front().output.cols();
  if (ny < 1) throw ConfigError("the model needs at least one output column. Fix: name it");
  if (nx < 1 && options.orders.nb > 0)
    throw ConfigError("nb > 0 needs at least one input column. Fix: name the inputs or use nb 0");
  const int lag = options.orders.max_lag();
  for (const IdentificationData& d : training) {
    if (d.input.cols() != nx || d.output.cols() != ny)
      throw InputError("the record has " + std::to_string(d.input.cols()) + " inputs and " +
                           std::to_string(d.output.cols()) + " outputs, the first had " +
                           std::to_string(nx) + " and " + std::to_string(ny),
                       record(d.source), "give every record the same columns");
    if (d.input.rows() != d.output.rows())
      throw InputError("the input has " + std::to_string(d.input.rows()) +
                           " samples but the output " + std::to_string(d.output.rows()),
                       record(d.source), "give inputs and outputs of the same samples");
    if (d.output.rows() <= lag)
      throw InputError("the record has " + std::to_string(d.output.rows()) +
                           " samples, too few for the orders (the regressor needs " +
                           std::to_string(lag) + " samples of history)",
                       record(d.source), "use a longer record or lower na, nb or nk");
    require_finite(d.input, "input", d.input_names, d.source, d.first_row);
    require_finite(d.output, "output", d.output_names, d.source, d.first_row);
  }
  return {nx, ny};
}

// A column that never changes carries no information: an input makes Θ undetermined, an
// output leaves nothing to identify.
void check_excitation(const std::vector<IdentificationData>& training, const ArxOrders& orders,
                      const Shape& shape) {
  const Index nx = shape.nx, ny = shape.ny;
  const IdentificationData& first = training.front();
  for (Index c = 0; c < nx + ny; ++c) {
    const bool is_input = c < nx;
    if (is_input && orders.nb == 0) continue;  // not in the model
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const IdentificationData& d : training) {
      const auto col = is_input ? d.input.col(c) : d.output.col(c - nx);
      lo = std::min(lo, col.minCoeff());
      hi = std::max(hi, col.maxCoeff());
    }
    if (hi - lo > 1e-12 * std::max(std::abs(hi), std::abs(lo))) continue;
    throw InputError((is_input ? column_label("input", c, first.input_names)
                               : column_label("output", c - nx, first.output_names)) +
                         " is constant (" + detail::number(lo) + ") over the training data" +
                         (is_input ? ": it excites nothing, and the ARX model is singular"
                                   : ": there is nothing to identify"),
                     record(first.source),
                     is_input ? "excite the system (vary that signal) or leave the column out"
                              : "check the output column, or train on a record in which it varies");
  }
}

// The latent variables' box, fitted to their values over the training data (none for ARX).
LatentBasis fit_latent_basis(const std::vector<IdentificationData>& training,
                             const IdentificationOptions& options, Index dim, Index total) {
  if (dim == 0) return {};
  const int lag = options.orders.max_lag();
  MatrixXd variables(total, dim);
  VectorXd v(dim);
  Index row = 0;
  for (const IdentificationData& d : training)
    for (Index t = lag; t < d.output.rows(); ++t, ++row) {
      latent_variables(options.orders, options.latent_lags, d.input, d.output, t, v);
      variables.row(row) = v.transpose();
    }
  return LatentBasis::fit(options.basis, options.basis_functions, variables, options.domain_scale);
}

// LAVA's P(0) = p0·I is a ridge of I/p0 on the regressors, which biases Θ when they are
// small (signals of 1e-3 units: by tens of per cent). Each regressor is therefore divided
// by its rms over the training data, and Θ scaled back afterwards: the factors 1/rms.
VectorXd regressor_units(const std::vector<IdentificationData>& training, const ArxOrders& orders,
                         Index n_phi, Index total) {
  const int lag = orders.max_lag();
  VectorXd phi(n_phi);
  VectorXd rms = VectorXd::Zero(n_phi);
  for (const IdentificationData& d : training)
    for (Index t = lag; t < d.output.rows(); ++t) {
      arx_regressor(orders, d.input, d.output, t, phi);
      rms.array() += phi.array().square();
    }
  rms = (rms / static_cast<double>(total)).cwiseSqrt();
  return (rms.array() > 0).select(rms.cwiseInverse(), 1.0);
}

// Every training sample through LAVA's recursion; returns the samples whose latent variables
// the basis clamped.
Index train_lava(Lava& lava, const std::vector<IdentificationData>& training,
                 const IdentificationOptions& options, const LatentBasis& basis,
                 const VectorXd& unit, Index total) {
  const ArxOrders& orders = options.orders;
  const int lag = orders.max_lag();
  const Index n_gamma = basis.size();
  VectorXd phi(unit.size()),
      v(latent_dimension(options, training.front().input.cols(), training.front().output.cols()));
  VectorXd gamma(n_gamma), y(training.front().output.cols());
  Index clamped = 0;
  Index done = 0;
  for (const IdentificationData& d : training) {
    for (Index t = lag; t < d.output.rows(); ++t, ++done) {
      arx_regressor(orders, d.input, d.output, t, phi);
      phi.array() *= unit.array();
      if (n_gamma > 0) {
        latent_variables(orders, options.latent_lags, d.input, d.output, t, v);
        if (basis.evaluate(v, gamma)) ++clamped;
      }
      y = d.output.row(t).transpose();
      lava.update(phi, gamma, y);
      if (options.progress && done % 2000 == 0) options.progress(done, total);
    }
  }
  if (options.progress) options.progress(total, total);
  return clamped;
}

// How far the ARX regressors repeat one another, with the warning when they nearly do.
struct Collinearity {
  double condition = 0;  ///< of the scaled Gram matrix of the regressors
  std::optional<std::string> warning;
};

Collinearity regressor_collinearity(const MatrixXd& phi_gram) {
  Collinearity out;
  // Scaled to a unit diagonal first, so that units (rad against 1) do not count, only
  // regressors that repeat one another.
  const VectorXd scale = phi_gram.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(
      scale.asDiagonal() * phi_gram * scale.asDiagonal(), Eigen::EigenvaluesOnly);
  const double lmax = eig.eigenvalues().maxCoeff();
  const double lmin = eig.eigenvalues().minCoeff();
  out.condition = lmin > 0 ? lmax / lmin : std::numeric_limits<double>::infinity();
  if (!(out.condition <= kMaxPhiGramCondition))
    out.warning =
        "the ARX regressors are nearly collinear (" +
        (std::isinf(out.condition) ? std::string("their scaled Gram matrix is numerically singular")
                                   : "condition number " + detail::number(out.condition) +
                                         " of their scaled Gram matrix") +
        "): the prediction is determined, through the small ridge "
        "of P(0), but the individual linear parameters are not. Lags of a smooth signal, or "
        "an angle that is the integral of a rate in the inputs, do this; lower nb to interpret "
        "Theta";
  return out;
}

}  // namespace

IdentifiedModel identify(const std::vector<IdentificationData>& training,
                         const IdentificationOptions& options) {
  options.validate();
  const Shape shape = check_training_shape(training, options);
  const Index nx = shape.nx, ny = shape.ny;
  const ArxOrders& orders = options.orders;
  const int lag = orders.max_lag();
  check_excitation(training, orders, shape);

  const IdentificationData& first = training.front();
  IdentifiedModel model;
  model.options = options;
  model.options.progress = nullptr;
  model.inputs = nx;
  model.outputs = ny;
  model.input_names = first.input_names;
  model.output_names = first.output_names;
  const Index n_phi = orders.size(nx, ny);
  const Index dim = latent_dimension(options, nx, ny);
  if (options.basis != BasisKind::kNone && dim == 0)
    throw ConfigError(
        "the latent part has no variables (ArxOrders::na = 0 and ArxOrders::nb = 0). Fix: use "
        "ArxOrders::nb >= 1 "
        "or no basis (IdentificationOptions::basis = none)");

  Index total = 0;
  for (const IdentificationData& d : training) total += d.output.rows() - lag;
  model.basis = fit_latent_basis(training, options, dim, total);
  if (total <= n_phi)
    throw InputError("the training data have " + std::to_string(total) +
                         " usable samples, not more than the " + std::to_string(n_phi) +
                         " linear parameters",
                     record(first.source), "use longer records or lower na, nb");

  const VectorXd unit = regressor_units(training, orders, n_phi, total);
  Lava lava(n_phi, model.basis.size(), ny, options.lava);
  model.training_clamped = train_lava(lava, training, options, model.basis, unit, total);
  model.training_samples = lava.samples();

  const Collinearity collinearity = regressor_collinearity(lava.phi_gram());
  model.phi_gram_condition = collinearity.condition;
  if (collinearity.warning) model.warnings.push_back(*collinearity.warning);
  model.theta = lava.theta() * unit.asDiagonal();
  model.z = lava.z();
  return model;
}

namespace {

void check_response_data(const IdentifiedModel& model, const Eigen::Ref<const MatrixXd>& input,
                         const Eigen::Ref<const MatrixXd>& output, Index init) {
  const Index lag = model.max_lag();
  detail::require(init >= lag, "the simulation needs at least " + std::to_string(lag) +
                                   " initial samples for the model's orders" + detail::got(init) +
                                   ". Fix: start after " +
                                   std::to_string(std::max<Index>(lag, 50)) +
                                   " samples (sysid::simulate(init))");
  if (input.cols() != model.inputs || output.cols() != model.outputs)
    throw InputError("the data have " + std::to_string(input.cols()) + " inputs and " +
                         std::to_string(output.cols()) + " outputs, the model " +
                         std::to_string(model.inputs) + " and " + std::to_string(model.outputs),
                     {}, "give the columns the model was identified with");
  if (input.rows() != output.rows())
    throw InputError("the input has " + std::to_string(input.rows()) + " samples but the output " +
                         std::to_string(output.rows()),
                     {}, "give inputs and outputs of the same samples");
  if (output.rows() <= init)
    throw InputError("the data have " + std::to_string(output.rows()) +
                         " samples, not more than the " + std::to_string(init) + " initial ones",
                     {}, "use a longer record or fewer initial samples (sysid::simulate(init))");
  require_finite(input, "input", model.input_names, {}, 0);
  require_finite(output, "output", model.output_names, {}, 0);
}

// Free run when `feedback`, else one step ahead.
ModelResponse respond(const IdentifiedModel& model, const Eigen::Ref<const MatrixXd>& input,
                      const Eigen::Ref<const MatrixXd>& output, Index init, bool feedback) {
  check_response_data(model, input, output, init);
  const ArxOrders& orders = model.options.orders;
  const Index n_phi = model.theta.cols();
  const Index n_gamma = model.basis.size();
  const Index dim = model.basis.dimension();
  ModelResponse r;
  r.output = output;
  r.init = init;
  VectorXd phi(n_phi), v(dim), gamma(n_gamma);
  for (Index t = init; t < output.rows(); ++t) {
    const Eigen::Ref<const MatrixXd> past =
        feedback ? Eigen::Ref<const MatrixXd>(r.output) : Eigen::Ref<const MatrixXd>(output);
    arx_regressor(orders, input, past, t, phi);
    VectorXd y = model.theta * phi;
    if (n_gamma > 0) {
      latent_variables(orders, model.options.latent_lags, input, past, t, v);
      if (model.basis.evaluate(v, gamma)) ++r.clamped;
      y.noalias() += model.z * gamma;
    }
    if (!y.allFinite()) {  // an unstable model: report where, keep no garbage
      r.diverged_at = t;
      r.output.bottomRows(output.rows() - t).setConstant(std::numeric_limits<double>::quiet_NaN());
      break;
    }
    r.output.row(t) = y.transpose();
  }
  return r;
}

}  // namespace

ModelResponse simulate(const IdentifiedModel& model, const Eigen::Ref<const MatrixXd>& input,
                       const Eigen::Ref<const MatrixXd>& output, Index init) {
  return respond(model, input, output, init, true);
}

ModelResponse predict(const IdentifiedModel& model, const Eigen::Ref<const MatrixXd>& input,
                      const Eigen::Ref<const MatrixXd>& output, Index init) {
  return respond(model, input, output, init, false);
}

namespace {

nlohmann::json rows_of(const MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The name of each entry of φ, e.g. "y1(t-1)", "phi1_hat_rad(t)", "1".
std::vector<std::string> regressor_names(const IdentifiedModel& m) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on operator+ of short strings.
  const auto entry = [](const std::vector<std::string>& names, char stem, Index i, int lag) {
    std::string text;
    if (i < static_cast<Index>(names.size())) {
      text = names[static_cast<std::size_t>(i)];
    } else {
      text.push_back(stem);
      text.append(std::to_string(i + 1));
    }
    text.append(lag == 0 ? "(t" : "(t-");
    if (lag != 0) text.append(std::to_string(lag));
    text.push_back(')');
    return text;
  };
  std::vector<std::string> out;
  const ArxOrders& o = m.options.orders;
  for (int lag = 1; lag <= o.na; ++lag)
    for (Index i = 0; i < m.outputs; ++i) out.push_back(entry(m.output_names, 'y', i, lag));
  for (int lag = 0; lag < o.nb; ++lag)
    for (Index i = 0; i < m.inputs; ++i) out.push_back(entry(m.input_names, 'x', i, o.nk + lag));
  if (o.intercept) out.emplace_back("1");
  return out;
}

template <typename T>
T field(const nlohmann::json& j, const char* key, const char* where) {
  if (!j.is_object() || !j.contains(key))
    throw ConfigError(std::string("the model file has no \"") + key + "\" in " + where +
                      ". Fix: use a model written by sysid::identify");
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    const nlohmann::json& value = j.at(key);
    if (!value.is_number_integer() || value.get<double>() < -1e9 || value.get<double>() > 1e9)
      throw ConfigError(std::string("the model file's \"") + key + "\" in " + where +
                        " must be a whole number (got " + value.dump() +
                        "). Fix: use a model written by sysid::identify");
  }
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw ConfigError(std::string("the model file's \"") + key + "\" in " + where +
                      " has the wrong type. Fix: use a model written by sysid::identify");
  }
}

MatrixXd matrix_field(const nlohmann::json& j, const char* key, Index rows, Index cols) {
  const auto values = field<std::vector<std::vector<double>>>(j, key, "the model");
  const bool empty_ok = rows == 0 || cols == 0;
  if (static_cast<Index>(values.size()) != rows && !(empty_ok && values.empty()))
    throw ConfigError(std::string("the model's \"") + key + "\" has " +
                      std::to_string(values.size()) + " rows, its config implies " +
                      std::to_string(rows) + ". Fix: use a model written by sysid::identify");
  MatrixXd m(rows, cols);
  for (Index r = 0; r < static_cast<Index>(values.size()); ++r) {
    if (static_cast<Index>(values[r].size()) != cols)
      throw ConfigError(std::string("row ") + std::to_string(r + 1) + " of the model's \"" + key +
                        "\" has " + std::to_string(values[r].size()) + " entries, its config " +
                        "implies " + std::to_string(cols) +
                        ". Fix: use a model written by sysid::identify");
    for (Index c = 0; c < cols; ++c) m(r, c) = values[r][c];
  }
  if (!m.allFinite())
    throw ConfigError(std::string("the model's \"") + key +
                      "\" has a value that is not finite. Fix: identify the model again");
  return m;
}

}  // namespace

nlohmann::json to_json(const IdentifiedModel& m) {
  const IdentificationOptions& o = m.options;
  nlohmann::json config = {{"na", o.orders.na},
                           {"nb", o.orders.nb},
                           {"nk", o.orders.nk},
                           {"intercept", o.orders.intercept},
                           {"basis", std::string(enum_name(o.basis))},
                           {"M", o.basis_functions},
                           {"latent_lags", o.latent_lags},
                           {"domain_scale", o.domain_scale},
                           {"sweeps", o.lava.sweeps},
                           {"initial_covariance", o.lava.initial_covariance},
                           {"n_inputs", m.inputs},
                           {"n_outputs", m.outputs},
                           {"inputs", m.input_names},
                           {"outputs", m.output_names}};
  nlohmann::json centre = nlohmann::json::array(), half = nlohmann::json::array();
  for (Index k = 0; k < m.basis.dimension(); ++k) {
    centre.push_back(m.basis.centre()(k));
    half.push_back(m.basis.half_width()(k));
  }
  return {{"format", "mova identified model"},
          {"version", 1},
          {"config", config},
          {"regressor", regressor_names(m)},
          {"Theta", rows_of(m.theta)},
          {"Z", rows_of(m.z)},
          {"nz", m.nz()},
          {"nonzero", m.nonzero()},
          {"basis",
           {{"kind", std::string(enum_name(m.basis.kind()))},
            {"functions", m.basis.functions()},
            {"size", m.basis.size()},
            {"centre", centre},
            {"half_width", half}}},
          {"training",
           {{"samples", m.training_samples},
            {"clamped", m.training_clamped},
            // null: numerically singular (JSON has no infinity)
            {"phi_gram_condition", std::isfinite(m.phi_gram_condition)
                                       ? nlohmann::json(m.phi_gram_condition)
                                       : nlohmann::json(nullptr)},
            {"warnings", m.warnings}}}};
}

IdentifiedModel model_from_json(const nlohmann::json& j) {
  const nlohmann::json config = field<nlohmann::json>(j, "config", "the model");
  IdentifiedModel m;
  IdentificationOptions& o = m.options;
  o.orders.na = field<int>(config, "na", "config");
  o.orders.nb = field<int>(config, "nb", "config");
  o.orders.nk = field<int>(config, "nk", "config");
  o.orders.intercept = field<bool>(config, "intercept", "config");
  o.basis = parse_enum<sysid::BasisKind>(field<std::string>(config, "basis", "config"));
  o.basis_functions = field<int>(config, "M", "config");
  o.latent_lags = field<int>(config, "latent_lags", "config");
  o.domain_scale = field<double>(config, "domain_scale", "config");
  o.lava.sweeps = field<int>(config, "sweeps", "config");
  o.lava.initial_covariance = field<double>(config, "initial_covariance", "config");
  o.validate();
  m.inputs = field<Index>(config, "n_inputs", "config");
  m.outputs = field<Index>(config, "n_outputs", "config");
  detail::require(m.inputs >= 0 && m.outputs >= 1 && m.inputs <= 10000 && m.outputs <= 10000,
                  "the model's config needs 0 <= n_inputs <= 10000 and 1 <= n_outputs <= 10000. "
                  "Fix: use a model "
                  "written by sysid::identify");
  // As identify() requires: x(t - nk - j) has no row to index in a record without inputs.
  detail::require(m.inputs >= 1 || o.orders.nb == 0,
                  "the model's config has nb = " + std::to_string(o.orders.nb) +
                      " and no inputs (n_inputs 0). Fix: use a model written by sysid::identify");
  m.input_names = field<std::vector<std::string>>(config, "inputs", "config");
  m.output_names = field<std::vector<std::string>>(config, "outputs", "config");
  m.theta = matrix_field(j, "Theta", m.outputs, o.orders.size(m.inputs, m.outputs));
  const Index dim = latent_dimension(o, m.inputs, m.outputs);
  if (dim > 0) {
    const nlohmann::json basis = field<nlohmann::json>(j, "basis", "the model");
    const auto centre = field<std::vector<double>>(basis, "centre", "basis");
    const auto half = field<std::vector<double>>(basis, "half_width", "basis");
    detail::require(
        static_cast<Index>(centre.size()) == dim && static_cast<Index>(half.size()) == dim,
        "the model's basis has " + std::to_string(centre.size()) +
            " variables, its config implies " + std::to_string(dim) +
            ". Fix: use a model written by sysid::identify");
    m.basis =
        LatentBasis(o.basis, o.basis_functions, Eigen::Map<const VectorXd>(centre.data(), dim),
                    Eigen::Map<const VectorXd>(half.data(), dim));
  }
  m.z = matrix_field(j, "Z", m.outputs, m.basis.size());
  if (j.contains("training")) {
    const nlohmann::json& t = j["training"];
    // Informative only: read when present, with the same type checks as the rest.
    if (t.contains("samples")) m.training_samples = field<Index>(t, "samples", "training");
    if (t.contains("clamped")) m.training_clamped = field<Index>(t, "clamped", "training");
    if (t.contains("phi_gram_condition"))
      m.phi_gram_condition = t["phi_gram_condition"].is_null()
                                 ? std::numeric_limits<double>::infinity()
                                 : field<double>(t, "phi_gram_condition", "training");
  }
  return m;
}

}  // namespace mova::sysid
