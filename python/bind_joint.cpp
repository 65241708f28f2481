// Joint-centre estimation for Python (Paper II): mova.JointOptions, mova.JointDataOptions and
// mova.estimate_joint_centre(recording, options=None, **kwargs), whose result is a
// mova._results.JointCentreResult with the names of `mova joint --json` (to_dict() =
// joint::to_json).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/joint/joint_centre.hpp"
#include "mova/joint/joint_centre_json.hpp"
#include "options_binding.hpp"
#include "result.hpp"

namespace mova::python {

namespace py = pybind11;

namespace {

py::object joint_result(const joint::JointResult& r) {
  // The scalars as `mova joint --json` has them (joint::to_json); vectors as NumPy arrays.
  const nlohmann::json j = joint::to_json(r);
  py::dict out;
  out["method"] = to_python(j["method"]);
  out["r1"] = r.r1;
  out["r2"] = r.r2;
  out["joint_in_sensor1"] = r.joint_in_sensor1();
  out["joint_in_sensor2"] = r.joint_in_sensor2();
  for (const char* key : {"cost", "samples_used", "excitation", "excitation_sensor1",
                          "excitation_sensor2", "condition"}) {
    out[key] = to_python(j[key]);
  }
  out["r_std"] = r.r_std_m;
  out["worst_std"] = to_python(j["worst_std"]);
  out["well_conditioned"] = r.well_conditioned;
  for (const char* key : {"converged", "iterations", "start_costs", "other_minima"}) {
    out[key] = to_python(j[key]);
  }
  return make_result("JointCentreResult", out, j);
}

}  // namespace

void bind_joint(py::module_& m) {
  using joint::JointDataOptions;
  using joint::JointOptions;
  OptionsClass<JointOptions>(m, "JointOptions", "The joint-centre estimator (Paper II)")
      .enum_field("method", &JointOptions::method,
                  "'ls' (6.14), 'ss' (6.15), 'sa' (6.20, sub-gradient) or 'irls' (SA by "
                  "reweighted Gauss-Newton)")
      .field("starts", &JointOptions::starts, "random starts of the iterative methods, >= 1")
      .field("start_std_m", &JointOptions::start_std_m, "[m] std of each start's components")
      .field("seed", &JointOptions::seed, "seed of the starts")
      .field("initial_guess", &JointOptions::initial_guess,
             "[m] (6,) [r1; r2] first start; empty: zero")
      .field("max_iterations", &JointOptions::max_iterations, "Gauss-Newton / IRLS iterations")
      .field("subgradient_iterations", &JointOptions::subgradient_iterations,
             "sub-gradient steps (sa)")
      .field("step_tol_m", &JointOptions::step_tol_m, "[m] stop when a step is shorter")
      .field("irls_delta", &JointOptions::irls_delta, "[m/s²] smallest smoothing of IRLS")
      .field("max_condition", &JointOptions::max_condition,
             "largest condition number of a well-conditioned result")
      .field("max_std_m", &JointOptions::max_std_m,
             "[m] largest std along the worst direction of a well-conditioned result")
      .finish()
      .def("validate", &JointOptions::validate);
  OptionsClass<JointDataOptions>(m, "JointDataOptions",
                                 "Which samples of the two IMUs the estimator uses")
      .field("threshold_rad_s", &JointDataOptions::threshold_rad_s,
             "[rad/s] samples where either gyroscope turns faster are used")
      .field("remove_gyr_bias", &JointDataOptions::remove_gyr_bias,
             "subtract each gyroscope's bias at its first rest")
      .field("orientations", &JointDataOptions::orientations,
             "estimate the orientations (needed by 'ls'; set for it)")
      .finish()
      .def("validate", &JointDataOptions::validate);

  m.def(
      "estimate_joint_centre",
      [](const py::object& recording, const py::object& options, const py::object& data_options,
         const py::kwargs& kwargs) {
        // Each keyword goes to the options class that has it: JointDataOptions' members
        // (threshold_rad_s, …) to the data selection, the others to the estimator.
        py::dict estimator_kwargs;
        py::dict data_kwargs;
        const py::tuple data_fields = py::type::of<JointDataOptions>().attr("_fields");
        for (const auto& [key, value] : kwargs) {
          (data_fields.contains(key) ? data_kwargs : estimator_kwargs)[key] = value;
        }
        // Without options the method is `mova joint`'s default, IRLS.
        JointOptions o;
        o.method = joint::JointMethod::kIrls;
        JointOptions o_given;
        try {
          o_given = options_from<JointOptions>(options.is_none() ? py::cast(o) : options,
                                               estimator_kwargs);
        } catch (const ConfigError& e) {
          throw ConfigError(std::string(e.what()) +
                            "; and JointDataOptions': threshold_rad_s, remove_gyr_bias, "
                            "orientations");
        }
        JointDataOptions d = options_from<JointDataOptions>(data_options, data_kwargs);
        if (!data_kwargs.contains("orientations"))
          d.orientations = o_given.method == joint::JointMethod::kLeastSquares;
        o_given.validate();
        d.validate();
        const Recording rec = from_object(recording);
        joint::JointResult r;
        {
          py::gil_scoped_release release;
          r = joint::estimate_joint_centre(joint::joint_data(rec, d), o_given);
        }
        return joint_result(r);
      },
      py::arg("recording"), py::arg("options") = py::none(), py::arg("data_options") = py::none(),
      "Joint centre of two IMUs on two links (Paper II): r1, r2 [m] from the joint centre to each\n"
      "sensor in its own frame (the joint is at -r_i), with the excitation of the motion.\n"
      "recording needs imus = [sensor 1, sensor 2] (read_recording of acc1_/gyr1_/acc2_/gyr2_).\n"
      "options: a JointOptions (None: its defaults with method='irls', as mova joint);\n"
      "data_options: a JointDataOptions; keywords set the members of either (method='ls',\n"
      "starts=5, seed=1, threshold_rad_s=1.2, …). Returns a JointCentreResult; to_dict() is\n"
      "`mova joint --json` without file, threshold_rad_s, notes and warnings.");
}

}  // namespace mova::python
