// Joint-centre estimation for Python (Paper II): mova.estimate_joint_centre(recording, ...) with
// the names of `mova joint --json`.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/joint/joint_centre.hpp"
#include "mova/joint/joint_centre_json.hpp"

namespace mova::python {

void bind_joint(pybind11::module_& m) {
  namespace py = pybind11;
  m.def(
      "estimate_joint_centre",
      [](const py::object& recording, const std::string& method, double threshold_rad_s, int starts,
         std::uint64_t seed) {
        joint::JointOptions o;
        o.method = parse_enum<joint::JointMethod>(method);
        o.starts = starts;
        o.seed = seed;
        joint::JointDataOptions d;
        d.threshold_rad_s = threshold_rad_s;
        d.orientations = o.method == joint::JointMethod::kLeastSquares;
        const Recording rec = from_object(recording);
        joint::JointResult r;
        {
          py::gil_scoped_release release;
          r = joint::estimate_joint_centre(joint::joint_data(rec, d), o);
        }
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
        for (const char* key : {"converged", "iterations", "start_costs"}) {
          out[key] = to_python(j[key]);
        }
        return out;
      },
      py::arg("recording"), py::arg("method") = "irls", py::arg("threshold_rad_s") = 1.2,
      py::arg("starts") = 5, py::arg("seed") = 1,
      "Joint centre of two IMUs on two links (Paper II): r1, r2 [m] from the joint centre to each\n"
      "sensor in its own frame (the joint is at -r_i), with the excitation of the motion.\n"
      "recording needs imus = [sensor 1, sensor 2] (read_recording of acc1_/gyr1_/acc2_/gyr2_).");
}

}  // namespace mova::python
