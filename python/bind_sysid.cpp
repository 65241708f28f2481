// Paper III's system identification for Python: the recursive LAVA estimator, the latent
// basis, identified models (training, free-run simulation, one-step prediction) and their JSON,
// with the names of the C++ API and of the model files.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/sysid/lava.hpp"
#include "mova/sysid/model.hpp"
#include "mova/sysid/regressors.hpp"
#include "options_binding.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A 1-D array is one channel (N × 1); a 2-D one is N samples × channels.
MatrixXd columns_of(const py::handle& object, const std::string& name) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(object);
  if (!a)
    throw ConfigError(name + " must be an array of numbers. Fix: pass a NumPy array of floats");
  if (a.ndim() == 1) return py::cast<VectorXd>(a);
  if (a.ndim() == 2) return py::cast<MatrixXd>(a);
  throw ConfigError(name + " must be a 1-D array or a 2-D array of N samples x channels, got " +
                    std::to_string(a.ndim()) + " dimensions. Fix: reshape the array");
}

// A vector from an array or a single number.
VectorXd vector_of(const py::handle& object, const std::string& name) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(object);
  if (!a) throw ConfigError(name + " must be a number or a 1-D array. Fix: pass a NumPy array");
  if (a.ndim() == 0) return VectorXd::Constant(1, *a.data());
  if (a.ndim() == 1) return py::cast<VectorXd>(a);
  throw ConfigError(name + " must be a 1-D array, got " + std::to_string(a.ndim()) +
                    " dimensions. Fix: flatten it");
}

py::object json_to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

nlohmann::json python_to_json(const py::object& object) {
  std::string text;
  if (py::isinstance<py::str>(object))
    text = object.cast<std::string>();
  else
    text = py::module_::import("json").attr("dumps")(object).cast<std::string>();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(std::string("the model is not valid JSON (") + e.what() +
                      "). Fix: pass what IdentifiedModel.to_json() returned");
  }
}

sysid::ModelResponse respond(const sysid::IdentifiedModel& model, const py::object& input,
                             const py::object& output, Index init, bool free_run) {
  const MatrixXd x = columns_of(input, "input");
  const MatrixXd y = columns_of(output, "output");
  py::gil_scoped_release release;
  return free_run ? sysid::simulate(model, x, y, init) : sysid::predict(model, x, y, init);
}

}  // namespace

void bind_sysid(pybind11::module_& m) {
  py::class_<sysid::Lava>(
      m, "Lava",
      "Recursive LAVA (docs/identification.md): y(t) = Theta phi(t) + Z gamma(t), "
      "Theta by recursive least squares from P(0) = initial_covariance * I, Z "
      "sparse by cyclic coordinate descent after each sample.")
      .def(py::init([](Index n_phi, Index n_gamma, Index n_outputs, int sweeps,
                       double initial_covariance) {
             sysid::LavaOptions o;
             o.sweeps = sweeps;
             o.initial_covariance = initial_covariance;
             return sysid::Lava(n_phi, n_gamma, n_outputs, o);
           }),
           py::arg("n_phi"), py::arg("n_gamma"), py::arg("n_outputs") = 1, py::arg("sweeps") = 3,
           py::arg("initial_covariance") = 1e5)
      .def(
          "update",
          [](sysid::Lava& lava, const py::object& phi, const py::object& gamma,
             const py::object& y) {
            const VectorXd p = vector_of(phi, "phi");
            const VectorXd g = gamma.is_none() ? VectorXd() : vector_of(gamma, "gamma");
            const VectorXd out = vector_of(y, "y");
            if (p.size() != lava.n_phi() || g.size() != lava.n_gamma() ||
                out.size() != lava.z().rows())
              throw ConfigError("Lava.update needs phi of " + std::to_string(lava.n_phi()) +
                                ", gamma of " + std::to_string(lava.n_gamma()) + " and y of " +
                                std::to_string(lava.z().rows()) + " entries (got " +
                                std::to_string(p.size()) + ", " + std::to_string(g.size()) + ", " +
                                std::to_string(out.size()) +
                                "). Fix: give the sizes the estimator was made with");
            lava.update(p, g, out);
          },
          py::arg("phi"), py::arg("gamma"), py::arg("y"),
          "One sample: phi(t), gamma(t) (None when n_gamma = 0) and the output y(t).")
      .def_property_readonly("theta", &sysid::Lava::theta, "Theta = Theta_bar - Z H^T (ny x nphi)")
      .def_property_readonly(
          "z", [](const sysid::Lava& l) { return MatrixXd(l.z()); }, "Z (ny x ngamma)")
      .def_property_readonly("samples", &sysid::Lava::samples, "samples seen")
      .def_property_readonly(
          "phi_gram", [](const sysid::Lava& l) { return MatrixXd(l.phi_gram()); },
          "sum of phi phi^T")
      .def_property_readonly("latent_gram", &sysid::Lava::latent_gram,
                             "the latent residual Gram T (ngamma x ngamma)");

  py::class_<sysid::LatentBasis>(m, "LatentBasis",
                                 "Tensor-product basis gamma(v) on the box centre +- half_width "
                                 "(j_1 fastest): 'laplace' (sin(pi j (s + L) / (2L)) / sqrt(L)) "
                                 "or 'fourier'; M^D functions.")
      .def(py::init([](const std::string& kind, int functions, const VectorXd& centre,
                       const VectorXd& half_width) {
             return sysid::LatentBasis(parse_enum<sysid::BasisKind>(kind), functions, centre,
                                       half_width);
           }),
           py::arg("kind"), py::arg("functions"), py::arg("centre"), py::arg("half_width"))
      .def_static(
          "fit",
          [](const std::string& kind, int functions, const py::object& samples, double scale) {
            const sysid::BasisKind basis_kind = parse_enum<sysid::BasisKind>(kind);
            const MatrixXd rows = columns_of(samples, "samples");
            py::gil_scoped_release release;
            return sysid::LatentBasis::fit(basis_kind, functions, rows, scale);
          },
          py::arg("kind"), py::arg("functions"), py::arg("samples"), py::arg("scale") = 1.3,
          "Centre = the column means of samples (rows are samples), half-width = scale * the "
          "largest deviation from it.")
      .def(
          "evaluate",
          [](const sysid::LatentBasis& b, const py::object& v, bool return_clamped) -> py::object {
            const auto a = py::array_t<double, py::array::forcecast>::ensure(v);
            const Index d = b.dimension();
            if (a && a.ndim() == 2) {  // one row per sample
              const MatrixXd rows = py::cast<MatrixXd>(a);
              if (rows.cols() != d)
                throw ConfigError("evaluate needs " + std::to_string(d) + " columns, got " +
                                  std::to_string(rows.cols()) + ". Fix: one column per variable");
              MatrixXd out(rows.rows(), b.size());
              std::vector<bool> clamped(static_cast<std::size_t>(rows.rows()));
              {
                py::gil_scoped_release release;  // N rows of pure C++
                VectorXd gamma(b.size());
                for (Index r = 0; r < rows.rows(); ++r) {
                  const VectorXd row = rows.row(r).transpose();
                  clamped[static_cast<std::size_t>(r)] = b.evaluate(row, gamma);
                  out.row(r) = gamma.transpose();
                }
              }
              if (return_clamped) return py::make_tuple(out, clamped);
              return py::cast(out);
            }
            const VectorXd x = vector_of(v, "v");
            if (x.size() != d)
              throw ConfigError("evaluate needs " + std::to_string(d) + " variables, got " +
                                std::to_string(x.size()) + ". Fix: one entry per variable");
            VectorXd gamma(b.size());
            const bool clamped = b.evaluate(x, gamma);
            if (return_clamped) return py::make_tuple(gamma, clamped);
            return py::cast(gamma);
          },
          py::arg("v"), py::arg("return_clamped") = false,
          "gamma(v) for one point (D entries) or for each row of an N x D array; with "
          "return_clamped also whether a variable was outside the box (clamped to its edge).")
      .def_property_readonly("kind",
                             [](const sysid::LatentBasis& b) { return to_string(b.kind()); })
      .def_property_readonly("functions", &sysid::LatentBasis::functions)
      .def_property_readonly("dimension", &sysid::LatentBasis::dimension)
      .def_property_readonly("size", &sysid::LatentBasis::size)
      .def_property_readonly("centre", &sysid::LatentBasis::centre)
      .def_property_readonly("half_width", &sysid::LatentBasis::half_width);

  py::class_<sysid::IdentifiedModel>(m, "IdentifiedModel",
                                     "An identified predictor y(t) = Theta phi(t) + Z gamma(t).")
      .def_readonly("theta", &sysid::IdentifiedModel::theta,
                    "ny x nphi: columns y(t-1)..y(t-na), x(t-nk)..x(t-nk-nb+1), 1")
      .def_readonly("z", &sysid::IdentifiedModel::z, "ny x ngamma")
      .def_property_readonly("nz", &sysid::IdentifiedModel::nz, "latent parameters ny * ngamma")
      .def_property_readonly("nonzero", &sysid::IdentifiedModel::nonzero, "||Z||_0")
      .def_property_readonly("max_lag", &sysid::IdentifiedModel::max_lag)
      .def_readonly("inputs", &sysid::IdentifiedModel::inputs)
      .def_readonly("outputs", &sysid::IdentifiedModel::outputs)
      .def_readonly("basis", &sysid::IdentifiedModel::basis)
      .def_readonly("training_samples", &sysid::IdentifiedModel::training_samples)
      .def_readonly("training_clamped", &sysid::IdentifiedModel::training_clamped)
      .def_readonly("phi_gram_condition", &sysid::IdentifiedModel::phi_gram_condition)
      .def(
          "to_json",
          [](const sysid::IdentifiedModel& model) { return json_to_python(sysid::to_json(model)); },
          "The model file's content as a dict (config, Theta, Z, nz, nonzero, basis, training).")
      .def(
          "to_dict",
          [](const sysid::IdentifiedModel& model) { return to_python(sysid::to_json(model)); },
          "As to_json(): `mova identify --json` without training.files and validation.");

  py::class_<sysid::ModelResponse>(m, "ModelResponse",
                                   "A free-run simulation or one-step prediction.")
      .def_readonly("output", &sysid::ModelResponse::output,
                    "N x ny; rows before init are the measured outputs")
      .def_readonly("init", &sysid::ModelResponse::init)
      .def_readonly("clamped", &sysid::ModelResponse::clamped,
                    "samples with a latent variable outside the basis' box")
      .def_readonly("diverged_at", &sysid::ModelResponse::diverged_at,
                    "first sample whose output was not finite, -1 when none (NaN from there)");

  OptionsClass<sysid::ArxOrders>(m, "ArxOrders", "The regressor phi(t) (7.3)")
      .field("na", &sysid::ArxOrders::na, "past outputs, >= 0")
      .field("nb", &sysid::ArxOrders::nb, "input lags, >= 0")
      .field("nk", &sysid::ArxOrders::nk, "delay of the first input lag, >= 0")
      .field("intercept", &sysid::ArxOrders::intercept, "the trailing 1")
      .finish()
      .def("validate", &sysid::ArxOrders::validate);
  OptionsClass<sysid::LavaOptions>(m, "LavaOptions", "Options of recursive LAVA")
      .field("sweeps", &sysid::LavaOptions::sweeps, "coordinate-descent passes over Z per sample")
      .field("initial_covariance", &sysid::LavaOptions::initial_covariance,
             "P(0) = initial_covariance * I of the least-squares part, > 0")
      .finish()
      .def("validate", &sysid::LavaOptions::validate);
  using sysid::IdentificationOptions;
  OptionsClass<IdentificationOptions>(m, "IdentificationOptions",
                                      "The model structure and how to fit it (Paper III)")
      .field("orders", &IdentificationOptions::orders, "ArxOrders: na, nb, nk, intercept")
      .enum_field("basis", &IdentificationOptions::basis,
                  "'laplace', 'fourier' or 'none' (the ARX model)")
      .field("basis_functions", &IdentificationOptions::basis_functions,
             "M per latent variable (n_gamma = M^D)")
      .field("latent_lags", &IdentificationOptions::latent_lags, "lags in gamma, >= 1")
      .field("domain_scale", &IdentificationOptions::domain_scale,
             "basis half-width per latent variable / its largest deviation, >= 1")
      .field("lava", &IdentificationOptions::lava, "LavaOptions: sweeps, initial_covariance")
      .finish()
      .def("validate", &IdentificationOptions::validate);

  m.def(
      "identify",
      [](const std::vector<py::tuple>& train, const py::object& options, const py::kwargs& kwargs) {
        // The keywords of before (and of mova identify's flags) name nested members: na, nb, nk,
        // intercept (orders), M (basis_functions), sweeps, initial_covariance (lava).
        py::dict rest(kwargs);
        py::dict orders;
        py::dict lava;
        for (const char* name : {"na", "nb", "nk", "intercept"})
          if (rest.contains(name)) orders[name] = rest.attr("pop")(name);
        for (const char* name : {"sweeps", "initial_covariance"})
          if (rest.contains(name)) lava[name] = rest.attr("pop")(name);
        if (rest.contains("M")) rest["basis_functions"] = rest.attr("pop")("M");
        IdentificationOptions o;
        try {
          o = options_from<IdentificationOptions>(options, rest);
        } catch (const ConfigError& e) {
          const std::string what = e.what();
          if (what.find(" of IdentificationOptions;") == std::string::npos) throw;
          throw ConfigError(what + "; and na, nb, nk, intercept, M, sweeps, initial_covariance");
        }
        py::object nested = py::cast(o);
        py::dict nested_kwargs;
        if (py::len(orders) > 0) nested_kwargs["orders"] = orders;
        if (py::len(lava) > 0) nested_kwargs["lava"] = lava;
        set_options(nested, nested_kwargs);
        o = nested.cast<IdentificationOptions>();
        std::vector<sysid::IdentificationData> data;
        for (std::size_t i = 0; i < train.size(); ++i) {
          if (train[i].size() != 2)
            throw ConfigError("training record " + std::to_string(i + 1) +
                              " must be a pair (input, output). Fix: pass [(u, y), ...]");
          sysid::IdentificationData d;
          d.input = columns_of(train[i][0], "input");
          d.output = columns_of(train[i][1], "output");
          d.source = train.size() > 1 ? "record " + std::to_string(i + 1) : "";
          data.push_back(std::move(d));
        }
        py::gil_scoped_release release;
        return sysid::identify(data, o);
      },
      py::arg("train"), py::arg("options") = py::none(),
      "Trains y(t) = Theta phi(t) + Z gamma(t) by recursive LAVA over the records [(input, "
      "output), ...] (1-D arrays or N x channels). options: an IdentificationOptions; keywords "
      "set its members (basis: 'laplace', 'fourier' or 'none' (ARX), basis_functions, "
      "latent_lags, domain_scale, orders={...}, lava={...}) and, as mova identify's flags, na, nb, "
      "nk, intercept, M, sweeps, initial_covariance.");

  m.def(
      "simulate",
      [](const sysid::IdentifiedModel& model, const py::object& input, const py::object& output,
         Index init) { return respond(model, input, output, init, true); },
      py::arg("model"), py::arg("input"), py::arg("output"), py::arg("init"),
      "Free-run simulation (7.6)-(7.7): the first init outputs are the measured ones, then the "
      "model's own outputs are fed back.");
  m.def(
      "predict",
      [](const sysid::IdentifiedModel& model, const py::object& input, const py::object& output,
         Index init) { return respond(model, input, output, init, false); },
      py::arg("model"), py::arg("input"), py::arg("output"), py::arg("init"),
      "One-step-ahead prediction from the measured data.");
  m.def(
      "model_from_json",
      [](const py::object& json) { return sysid::model_from_json(python_to_json(json)); },
      py::arg("json"), "The inverse of IdentifiedModel.to_json() (a dict or a JSON string).");
}

}  // namespace mova::python
