// The streaming orientation EKF for Python: mova.OrientationEkf with a per-sample update() and an
// update_batch() that loops in C++ with the GIL released (include/mova/orientation/ekf.hpp).
//
// VQF's Python wrapper offers the same two forms (a per-sample update and an updateBatch that
// loops in C++); bench/python_ekf_overhead.py measures what the per-sample form costs here.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/core/frames.hpp"
#include "mova/orientation/ekf.hpp"
#include "mova/orientation/ekf_json.hpp"
#include "mova/orientation/estimate.hpp"
#include "options_binding.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;
using orientation::EkfUpdateInfo;
using orientation::MagneticReference;
using orientation::OrientationOptions;
using Ekf = orientation::OrientationEkf<double>;
using State = Ekf::State;
using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Rows3Ref = Eigen::Ref<const Rows3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// The filter and a flag that update_batch holds while it runs without the GIL: another thread
// touching the same filter meanwhile would race, so it gets an error instead.
struct PyEkf {
  explicit PyEkf(const OrientationOptions& options) : ekf(options) {}
  explicit PyEkf(const Ekf& other) : ekf(other) {}
  Ekf ekf;
  std::atomic<bool> busy{false};
};

// Every call but update_batch's loop holds the GIL, so checking the flag under it is enough.
Ekf& idle(PyEkf& f) {
  if (f.busy.load()) {
    throw Error(
        "this OrientationEkf is running update_batch in another thread. Fix: give each thread "
        "its own filter (copy.copy(ekf))");
  }
  return f.ekf;
}

class BusyFlag {
 public:
  explicit BusyFlag(PyEkf& f) : f_(f) {
    idle(f);
    f_.busy.store(true);
  }
  ~BusyFlag() { f_.busy.store(false); }
  BusyFlag(const BusyFlag&) = delete;
  BusyFlag& operator=(const BusyFlag&) = delete;

 private:
  PyEkf& f_;
};

std::string shape_of(const py::handle& obj) {
  if (py::hasattr(obj, "shape")) return py::str(obj.attr("shape")).cast<std::string>();
  return "a " + py::type::handle_of(obj).attr("__name__").cast<std::string>();  // not an array
}

// NumPy arrays of strings, objects or booleans are not measurements (np.asarray would turn an
// object None into NaN, which the filter would silently skip).
void require_numbers(const py::handle& obj, const char* name, const char* unit) {
  if (!py::isinstance<py::array>(obj)) return;
  const auto kind = py::reinterpret_borrow<py::array>(obj).dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw ConfigError(std::string(name) + " must hold numbers [" + unit + "], got dtype " +
                      py::str(obj.attr("dtype")).cast<std::string>());
  }
}

std::string type_name(const py::handle& obj) {
  return py::type::handle_of(obj).attr("__name__").cast<std::string>();
}

// Three values of one sample: a float64 (3,) array straight from its buffer (the fast path),
// a tuple or list of 3 numbers, or anything np.asarray turns into 3 float64 values. NaN is
// allowed (the filter skips that measurement).
Eigen::Vector3d read3(const py::handle& obj, const char* name, const char* unit) {
  const auto wrong = [&](const std::string& got) {
    return ConfigError(std::string(name) + " must have 3 values [" + unit + "], got " + got);
  };
  if (py::array_t<double>::check_(obj)) {
    const auto a = py::reinterpret_borrow<py::array_t<double>>(obj);
    if (a.ndim() != 1 || a.shape(0) != 3) throw wrong("shape " + shape_of(obj));
    const auto u = a.unchecked<1>();
    return {u(0), u(1), u(2)};
  }
  if (PyTuple_Check(obj.ptr()) || PyList_Check(obj.ptr())) {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
    if (s.size() != 3) throw wrong(std::to_string(s.size()) + " values");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      v(i) = PyFloat_AsDouble(PyTuple_Check(obj.ptr()) ? PyTuple_GET_ITEM(obj.ptr(), i)
                                                       : PyList_GET_ITEM(obj.ptr(), i));
      if (v(i) == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        throw wrong("a non-number at index " + std::to_string(i));
      }
    }
    return v;
  }
  require_numbers(obj, name, unit);
  const auto a = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!a) throw wrong(py::repr(obj).cast<std::string>() + " (not numbers)");
  if (a.ndim() != 1 || a.shape(0) != 3) throw wrong("shape " + shape_of(a));
  return {a.at(0), a.at(1), a.at(2)};
}

double read_dt(const py::handle& obj) {
  double dt = 0.0;
  try {
    dt = obj.cast<double>();
  } catch (const py::cast_error&) {
    throw ConfigError("dt must be a number [s], got " + py::repr(obj).cast<std::string>());
  }
  if (!(std::isfinite(dt) && dt >= 0.0)) {
    throw ConfigError("dt must be a finite time step >= 0 [s] (0 for the first sample), got " +
                      py::repr(obj).cast<std::string>());
  }
  return dt;
}

// An (N, 3) input of update_batch as a C-contiguous float64 array: the caller's own array when it
// is one (no copy), otherwise one converted copy (F-order, strided, integer, read-only copies are
// fine: nothing is written).
py::array_t<double, py::array::c_style> samples3(const py::handle& obj, const char* name,
                                                 const char* unit) {
  require_numbers(obj, name, unit);
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) {
    throw ConfigError(std::string(name) + " must be an (N, 3) array of numbers [" + unit +
                      "], got a " + type_name(obj));
  }
  if (a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) < 1) {
    throw ConfigError(std::string(name) + " must be an (N, 3) array [" + unit +
                      "] with N >= 1, got shape " + shape_of(a));
  }
  return a;
}

Rows3Ref as_rows(const py::array_t<double, py::array::c_style>& a) {
  return Eigen::Map<const Rows3>(a.data(), a.shape(0), 3);
}

// The loop update_batch runs and _ekf_loop_seconds times: one update per row, q_ns (wxyz) of
// each into `out` (N×4, row-major). dt has N values or one for all. Stops at the first row whose
// orientation is not finite and returns it (N when there is none). Pure C++: runs without the
// GIL.
Eigen::Index run_batch(Ekf& ekf, const Rows3Ref& gyr, const Rows3Ref& acc, const Rows3Ref* mag,
                       const double* dt, bool dt_per_sample, double* out) {
  const Eigen::Index n = gyr.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    const double step = dt[dt_per_sample ? k : 0];
    if (mag != nullptr) {
      ekf.update(gyr.row(k).transpose(), acc.row(k).transpose(), mag->row(k).transpose(), step);
    } else {
      ekf.update(gyr.row(k).transpose(), acc.row(k).transpose(), step);
    }
    const auto& q = ekf.q_ns();
    if (!q.coeffs().allFinite()) return k;
    double* row = out + 4 * k;
    row[0] = q.w();
    row[1] = q.x();
    row[2] = q.y();
    row[3] = q.z();
  }
  return n;
}

std::string vec_text(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) s += ", ";
    s += py::repr(py::float_(v(i))).cast<std::string>();
  }
  return s + "]";
}

// A NaN sample is skipped by the filter; a finite but impossible one (|gyr| = 1e200 rad/s, a
// unit mix-up) can still make the orientation overflow, and every later one with it.
Error not_finite(const std::string& sample, const Eigen::Vector3d& gyr, const Eigen::Vector3d& acc,
                 const std::optional<Eigen::Vector3d>& mag) {
  return Error("the orientation is not finite after " + sample + " (gyr = " + vec_text(gyr) +
               " rad/s, acc = " + vec_text(acc) + " m/s²" +
               (mag ? ", mag = " + vec_text(*mag) + " µT" : std::string()) +
               "): a value no sensor measures. Fix: check the units, drop or clip that sample, "
               "then initialize() or set_state() the filter again (it is unusable now)");
}

// The inputs of update_batch, converted and checked with the GIL held.
struct BatchInputs {
  py::array_t<double, py::array::c_style> gyr, acc;
  std::optional<py::array_t<double, py::array::c_style>> mag;
  std::vector<double> dt;
  bool dt_per_sample = false;

  BatchInputs(const py::handle& gyr_obj, const py::handle& acc_obj, const py::handle& dt_obj,
              const py::handle& mag_obj)
      : gyr(samples3(gyr_obj, "gyr", "rad/s")), acc(samples3(acc_obj, "acc", "m/s²")) {
    const py::ssize_t n = gyr.shape(0);
    if (acc.shape(0) != n) {
      throw ConfigError("acc has " + std::to_string(acc.shape(0)) + " rows but gyr has " +
                        std::to_string(n) + ". Fix: give one row per sample in each");
    }
    if (!mag_obj.is_none()) {
      mag = samples3(mag_obj, "mag", "µT");
      if (mag->shape(0) != n) {
        throw ConfigError("mag has " + std::to_string(mag->shape(0)) + " rows but gyr has " +
                          std::to_string(n) + ". Fix: give one row per sample in each");
      }
    }
    if (py::isinstance<py::float_>(dt_obj) || py::isinstance<py::int_>(dt_obj) ||
        (py::hasattr(dt_obj, "ndim") && dt_obj.attr("ndim").cast<int>() == 0)) {
      dt.push_back(read_dt(dt_obj));
      return;
    }
    const auto a = py::array_t<double, py::array::forcecast>::ensure(dt_obj);
    if (!a || a.ndim() != 1 || a.shape(0) != n) {
      throw ConfigError("dt must be a number or an (N,) array [s] with N = " + std::to_string(n) +
                        " (the rows of gyr), got " +
                        (a ? "shape " + shape_of(a) : py::repr(dt_obj).cast<std::string>()));
    }
    dt_per_sample = true;
    dt.resize(static_cast<std::size_t>(n));
    for (py::ssize_t k = 0; k < n; ++k) {
      const double step = a.at(k);
      if (!(std::isfinite(step) && step >= 0.0)) {
        throw ConfigError("dt[" + std::to_string(k) +
                          "] must be a finite time step >= 0 [s], got " + std::to_string(step));
      }
      dt[static_cast<std::size_t>(k)] = step;
    }
  }

  [[nodiscard]] Eigen::Index rows() const { return gyr.shape(0); }
};

py::array_t<double> vector_array(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

py::array_t<double> wxyz_array(const Quat<double>& q) {
  return vector_array(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
}

Quat<double> read_quaternion(const py::handle& obj) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 1 || a.shape(0) != 4) {
    throw ConfigError("q_ns must have 4 values [w, x, y, z], got " +
                      (a ? "shape " + shape_of(a) : py::repr(obj).cast<std::string>()));
  }
  const Quat<double> q(a.at(0), a.at(1), a.at(2), a.at(3));
  if (!q.coeffs().allFinite() || q.coeffs().norm() == 0.0) {
    throw ConfigError("q_ns must be a finite, non-zero quaternion [w, x, y, z], got " +
                      py::repr(obj).cast<std::string>());
  }
  return q;
}

Mat6 read_covariance(const py::handle& obj) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(0) != 6 || a.shape(1) != 6) {
    throw ConfigError("covariance must be a 6×6 array of [η; δb] [rad², rad²/s², rad²/s], got " +
                      (a ? "shape " + shape_of(a) : py::repr(obj).cast<std::string>()));
  }
  Mat6 P;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) P(i, j) = a.at(i, j);
  if (!P.allFinite()) throw ConfigError("covariance must be finite");
  const double asymmetry = (P - P.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-12 * std::max(1.0, P.cwiseAbs().maxCoeff())) {
    throw ConfigError("covariance must be symmetric, got |P - Pᵀ| up to " +
                      py::repr(py::float_(asymmetry)).cast<std::string>());
  }
  const double smallest =
      Eigen::SelfAdjointEigenSolver<Mat6>(P, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  if (smallest < 0.0) {
    throw ConfigError("covariance must be positive semi-definite, got an eigenvalue of " +
                      py::repr(py::float_(smallest)).cast<std::string>());
  }
  return P;
}

// A MagneticReference, or a field m_n [µT] in the navigation frame it is made from.
MagneticReference read_reference(const py::handle& obj, const OrientationOptions& o) {
  if (obj.is_none()) return {};
  if (py::isinstance<MagneticReference>(obj)) return obj.cast<MagneticReference>();
  const Eigen::Vector3d m = read3(obj, "mag_reference", "µT, the field in the navigation frame");
  if (!m.allFinite() || m.norm() == 0.0) {
    throw ConfigError("mag_reference must be a finite, non-zero field [µT]");
  }
  const double norm = m.norm();
  return {m, norm, std::asin(std::clamp(-m.dot(up_n(o.frame)) / norm, -1.0, 1.0))};
}

py::object state_to_python(const State& s) { return to_python(orientation::to_json(s)); }

State state_from_text(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(std::string("the OrientationEkf.State text is not JSON: ") + e.what(), {},
                     "give what OrientationEkf.State.to_json() returned");
  }
  return orientation::ekf_state_from_json(j);
}

void bind_state(py::class_<PyEkf>& ekf_class) {
  py::class_<State>(ekf_class, "State",
                    "Everything the filter carries between samples (orientation, bias, "
                    "covariance, magnetometer reference, the low-pass and detector memories): "
                    "set_state() on a filter with the same options continues bit for bit. "
                    "Copyable and picklable (through the library's JSON, exact).")
      .def_property_readonly(
          "q_ns", [](const State& s) { return wxyz_array(s.q_ns); }, "[w, x, y, z] (4,)")
      .def_property_readonly(
          "gyr_bias", [](const State& s) { return vector_array(s.gyr_bias); }, "[rad/s] (3,)")
      .def_property_readonly(
          "covariance", [](const State& s) { return Eigen::MatrixXd(s.covariance); },
          "(6, 6) of [η; δb] [rad², rad²/s², rad²/s]")
      .def_property_readonly(
          "mag_reference", [](const State& s) { return s.mag_reference; },
          "MagneticReference in use")
      .def("to_dict", &state_to_python,
           "Every member as the library's JSON (orientation::to_json, \"version\": 1).")
      .def(
          "to_json", [](const State& s) { return orientation::to_json(s).dump(); },
          "The state as JSON text (exact: doubles in their shortest round-trip form).")
      .def_static("from_json", &state_from_text, py::arg("text"),
                  "The state that to_json() wrote; mova.Error naming a missing or bad member.")
      .def("__eq__",
           [](const State& a, const py::object& b) {
             return py::isinstance<State>(b) &&
                    orientation::to_json(a) == orientation::to_json(b.cast<State>());
           })
      .def("__copy__", [](const State& s) { return State(s); })
      .def("__deepcopy__", [](const State& s, const py::dict&) { return State(s); })
      .def(py::pickle([](const State& s) { return orientation::to_json(s).dump(); },
                      [](const std::string& text) { return state_from_text(text); }))
      .def("__repr__", [](const State& s) {
        return "OrientationEkf.State(q_ns=" +
               vec_text(Eigen::Vector4d(s.q_ns.w(), s.q_ns.x(), s.q_ns.y(), s.q_ns.z())) +
               ", gyr_bias=" + vec_text(s.gyr_bias) + ")";
      });
}

}  // namespace

void bind_ekf(py::module_& m) {
  using py::arg;
  py::class_<EkfUpdateInfo>(m, "EkfUpdateInfo", "What the last OrientationEkf.update did.")
      .def_readonly("gyr_valid", &EkfUpdateInfo::gyr_valid,
                    "time update applied (False for a NaN gyroscope sample)")
      .def_readonly("acc_used", &EkfUpdateInfo::acc_used,
                    "accelerometer update applied (gate passed)")
      .def_readonly("mag_used", &EkfUpdateInfo::mag_used, "magnetometer update applied")
      .def_readonly("mag_disturbed", &EkfUpdateInfo::mag_disturbed,
                    "magnetometer sample rejected as disturbed")
      .def_readonly("at_rest", &EkfUpdateInfo::at_rest,
                    "rest detected; bias updated from the gyroscope")
      .def("__repr__", [](const EkfUpdateInfo& i) {
        const auto b = [](bool v) { return v ? "True" : "False"; };
        return std::string("EkfUpdateInfo(gyr_valid=") + b(i.gyr_valid) +
               ", acc_used=" + b(i.acc_used) + ", mag_used=" + b(i.mag_used) +
               ", mag_disturbed=" + b(i.mag_disturbed) + ", at_rest=" + b(i.at_rest) + ")";
      });

  py::class_<MagneticReference>(
      m, "MagneticReference",
      "Reference of the magnetometer updates: the field in the navigation frame, norm and dip.")
      .def(py::init([](const Eigen::Vector3d& field_n, double norm_uT, double dip_rad) {
             return MagneticReference{field_n, norm_uT, dip_rad};
           }),
           arg("field_n") = Eigen::Vector3d::Zero(), arg("norm_uT") = 0.0, arg("dip_rad") = 0.0,
           "field_n (3,) [µT] in the navigation frame, its norm [µT] and dip below the "
           "horizontal [rad]; zero = unknown. OrientationEkf.initialize also takes field_n "
           "alone and works out the rest.")
      .def_readonly("field_n", &MagneticReference::field_n, "[µT] (3,) navigation frame")
      .def_readonly("norm_uT", &MagneticReference::norm_uT, "[µT] |field_n|")
      .def_readonly("dip_rad", &MagneticReference::dip_rad, "[rad] angle below the horizontal")
      .def_property_readonly("valid", &MagneticReference::valid, "norm_uT > 0")
      .def("__repr__", [](const MagneticReference& r) {
        return "MagneticReference(field_n=" + vec_text(r.field_n) +
               ", norm_uT=" + py::repr(py::float_(r.norm_uT)).cast<std::string>() +
               ", dip_rad=" + py::repr(py::float_(r.dip_rad)).cast<std::string>() + ")";
      });

  py::class_<PyEkf> ekf_class(
      m, "OrientationEkf",
      "Streaming orientation EKF (thesis 3.2, docs/orientation.md): feed samples one at a time "
      "with update(), or many with update_batch() (a loop in C++, GIL released).\n\n"
      "OrientationEkf(options=None, **kwargs): kwargs are OrientationOptions members. The filter "
      "starts level with a unit covariance; call initialize() with a known pose. Units: gyr "
      "[rad/s], acc [m/s²] (specific force), mag [µT], dt [s]; quaternions [w, x, y, z] rotate "
      "sensor coordinates into the navigation frame.");
  bind_state(ekf_class);
  ekf_class
      .def(py::init([](const py::object& options, const py::kwargs& kwargs) {
             const OrientationOptions o = options_from<OrientationOptions>(options, kwargs);
             o.validate();
             return std::make_unique<PyEkf>(o);
           }),
           arg("options") = py::none())
      .def(
          "initialize",
          [](PyEkf& f, const py::object& q_ns, const py::object& gyr_bias,
             const py::object& covariance, const py::object& mag_reference) {
            const OrientationOptions& o = f.ekf.options();  // never changes: safe to read
            const Quat<double> q = read_quaternion(q_ns);
            const Eigen::Vector3d b = read3(gyr_bias, "gyr_bias", "rad/s");
            if (!b.allFinite()) throw ConfigError("gyr_bias must be finite [rad/s]");
            const Mat6 P = covariance.is_none() ? orientation::initial_covariance(o, false)
                                                : read_covariance(covariance);
            const MagneticReference ref = read_reference(mag_reference, o);
            idle(f).initialize(q, b, P, ref);
          },
          arg("q_ns"), arg("gyr_bias") = py::make_tuple(0.0, 0.0, 0.0),
          arg("covariance") = py::none(), arg("mag_reference") = py::none(),
          "Start from a known state: q_ns [w, x, y, z] (normalised), gyr_bias (3,) [rad/s], "
          "covariance (6, 6) of [η; δb] (None: 10° tilt, 20° heading (0.1° without a "
          "magnetometer) and the options' bias prior, the batch estimator's start without an "
          "initial rest), mag_reference (a "
          "MagneticReference or the field (3,) [µT] in the navigation frame; None: unknown).")
      .def(
          "reset_filters",
          [](PyEkf& f, const py::object& acc) {
            const Eigen::Vector3d a = read3(acc, "acc", "m/s²");
            idle(f).reset_filters(a);
          },
          arg("acc"),
          "Restart the accelerometer low-pass on acc [m/s²] (as if the sensor had rested with "
          "it) and the rest detector, keeping the estimate; estimate_orientation does this with "
          "the first sample after initialising.")
      .def(
          "update",
          [](PyEkf& f, const py::handle& gyr, const py::handle& acc, const py::handle& dt,
             const py::handle& mag) {
            // The GIL stays held: releasing and taking it back costs about as much as the
            // update itself. The arguments are converted before the busy check, since a
            // conversion may run Python code that lets another thread start update_batch.
            const Eigen::Vector3d g = read3(gyr, "gyr", "rad/s");
            const Eigen::Vector3d a = read3(acc, "acc", "m/s²");
            const double step = read_dt(dt);
            std::optional<Eigen::Vector3d> m3;
            if (!mag.is_none()) m3 = read3(mag, "mag", "µT");
            Ekf& ekf = idle(f);
            if (m3) {
              ekf.update(g, a, *m3, step);
            } else {
              ekf.update(g, a, step);
            }
            if (!ekf.q_ns().coeffs().allFinite()) throw not_finite("this sample", g, a, m3);
          },
          arg("gyr"), arg("acc"), arg("dt"), arg("mag") = py::none(),
          "One sample: gyr (3,) [rad/s], acc (3,) [m/s²], dt [s] since the previous sample (0 "
          "for the first), mag (3,) [µT] or None. A NaN gyr or acc sample is skipped (see "
          "last).")
      .def(
          "update_batch",
          [](PyEkf& f, const py::handle& gyr, const py::handle& acc, const py::handle& dt,
             const py::handle& mag) {
            const BatchInputs in(gyr, acc, dt, mag);
            const Eigen::Index n = in.rows();
            py::array_t<double> out({static_cast<py::ssize_t>(n), py::ssize_t{4}});
            double* q = out.mutable_data();
            const Rows3Ref g = as_rows(in.gyr), a = as_rows(in.acc);
            std::optional<Rows3Ref> m3;
            if (in.mag) m3.emplace(as_rows(*in.mag));
            Eigen::Index bad = n;
            {
              const BusyFlag busy(f);  // after the conversions, which may run Python code
              const py::gil_scoped_release release;
              bad = run_batch(f.ekf, g, a, m3 ? &*m3 : nullptr, in.dt.data(), in.dt_per_sample, q);
            }
            if (bad < n) {
              throw not_finite(
                  "row " + std::to_string(bad), g.row(bad).transpose(), a.row(bad).transpose(),
                  m3 ? std::optional<Eigen::Vector3d>(m3->row(bad).transpose()) : std::nullopt);
            }
            return out;
          },
          arg("gyr"), arg("acc"), arg("dt"), arg("mag") = py::none(),
          "N samples at once, looped in C++ with the GIL released: gyr, acc (and mag) (N, 3) "
          "[rad/s, m/s², µT] (C-contiguous float64 is read in place; anything else is copied "
          "once), dt a number or (N,) [s]. Returns q_ns after each sample, (N, 4) [w x y z]; the "
          "same, bit for bit, as N calls of update(). last describes the final sample.")
      .def_property_readonly(
          "q_ns", [](PyEkf& f) { return wxyz_array(idle(f).q_ns()); },
          "current orientation [w, x, y, z] (a copy)")
      .def_property_readonly(
          "gyr_bias", [](PyEkf& f) { return vector_array(idle(f).gyr_bias()); },
          "[rad/s] current gyroscope-bias estimate (a copy)")
      .def_property_readonly(
          "covariance", [](PyEkf& f) { return Eigen::MatrixXd(idle(f).covariance()); },
          "(6, 6) covariance of [η; δb], η in the navigation frame [rad², rad²/s², rad²/s]")
      .def_property_readonly(
          "mag_reference", [](PyEkf& f) { return idle(f).mag_reference(); },
          "the MagneticReference in use (the filter may replace it, see the options)")
      .def_property_readonly(
          "last", [](PyEkf& f) { return idle(f).last(); },
          "EkfUpdateInfo: what the last update did (reset by initialize and set_state)")
      .def_property_readonly(
          "options", [](PyEkf& f) { return idle(f).options(); },
          "the OrientationOptions (a copy: changing it does not change the filter)")
      .def(
          "state", [](PyEkf& f) { return idle(f).state(); },
          "The state between samples (an OrientationEkf.State, a copy).")
      .def(
          "set_state", [](PyEkf& f, const State& s) { idle(f).set_state(s); }, arg("state"),
          "Continue from a state that state() returned, from this filter or one with the same "
          "options; mova.Error naming the member when it is not one this filter can be in.")
      .def("__copy__", [](PyEkf& f) { return std::make_unique<PyEkf>(idle(f)); })
      .def("__deepcopy__",
           [](PyEkf& f, const py::dict&) { return std::make_unique<PyEkf>(idle(f)); })
      .def(py::pickle(
          [](PyEkf& f) {
            const Ekf& ekf = idle(f);
            return py::make_tuple(py::cast(ekf.options()).attr("to_dict")(),
                                  orientation::to_json(ekf.state()).dump());
          },
          [](const py::tuple& t) {
            if (t.size() != 2) throw InputError("bad OrientationEkf pickle", {}, "pickle it again");
            py::object options = py::cast(OrientationOptions{});
            set_options(options, t[0].cast<py::dict>());
            auto f = std::make_unique<PyEkf>(options.cast<OrientationOptions>());
            f->ekf.set_state(state_from_text(t[1].cast<std::string>()));
            return f;
          }))
      .def("__repr__", [](PyEkf& f) {
        const Ekf& ekf = idle(f);
        const Quat<double>& q = ekf.q_ns();
        return "OrientationEkf(q_ns=" + vec_text(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())) +
               ", gyr_bias=" + vec_text(ekf.gyr_bias()) + " rad/s, frame='" +
               to_string(ekf.options().frame) + "', magnetometer='" +
               to_string(ekf.options().magnetometer) + "')";
      });

  m.def(
      "_ekf_loop_seconds",
      [](const py::handle& gyr, const py::handle& acc, const py::handle& dt, const py::handle& mag,
         int repeats, const py::object& options) {
        const OrientationOptions o = options_from<OrientationOptions>(options, py::dict());
        const BatchInputs in(gyr, acc, dt, mag);
        const Rows3Ref g = as_rows(in.gyr), a = as_rows(in.acc);
        std::optional<Rows3Ref> m3;
        if (in.mag) m3.emplace(as_rows(*in.mag));
        std::vector<double> q(static_cast<std::size_t>(4 * in.rows()));
        std::vector<double> seconds;
        const py::gil_scoped_release release;
        for (int r = 0; r < repeats; ++r) {
          Ekf ekf(o);
          const auto start = std::chrono::steady_clock::now();
          run_batch(ekf, g, a, m3 ? &*m3 : nullptr, in.dt.data(), in.dt_per_sample, q.data());
          seconds.push_back(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        }
        return seconds;
      },
      arg("gyr"), arg("acc"), arg("dt"), arg("mag") = py::none(), arg("repeats") = 5,
      arg("options") = py::none(),
      "Private (bench/python_ekf_overhead.py): seconds of each of `repeats` runs of "
      "update_batch's C++ loop on a fresh filter, timed in-process with steady_clock.");
}

}  // namespace mova::python
