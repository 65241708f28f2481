// Python bindings of the control area: LTI tools, the CARE, multisines, low-pass noise and the
// joint input-output FRF. NumPy in, NumPy out; results with several parts are dicts.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <complex>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "mova/control/frf.hpp"
#include "mova/control/frf_json.hpp"
#include "mova/control/lti.hpp"
#include "mova/control/multisine.hpp"
#include "mova/control/noise.hpp"
#include "mova/core/error.hpp"
#include "result.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;

// A 1-D array is one channel (N × 1); a 2-D one is N samples × channels.
Eigen::MatrixXd as_columns(const py::array& a, const std::string& name) {
  try {
    if (a.ndim() == 1) return py::cast<Eigen::VectorXd>(a);
    if (a.ndim() == 2) return py::cast<Eigen::MatrixXd>(a);
  } catch (const py::cast_error&) {
    throw ConfigError(name + " must be an array of real numbers, got dtype " +
                      py::str(a.dtype()).cast<std::string>() +
                      ". Fix: convert it, e.g. numpy.asarray(" + name + ", dtype=float)");
  }
  throw ConfigError(name + " must be a 1-D array or a 2-D array of N samples x channels, got " +
                    std::to_string(a.ndim()) + " dimensions. Fix: reshape the array");
}

py::dict multisine_dict(const control::Multisine& m) {
  py::dict out;
  out["f_hz"] = m.f_hz;
  out["phase_rad"] = m.phase_rad;
  out["amplitude"] = m.amplitude;
  out["period_s"] = m.period_s;
  out["invert_after_periods"] = m.invert_after_periods;
  return out;
}

control::Multisine multisine_from(const py::dict& design) {
  for (const char* key : {"f_hz", "phase_rad", "amplitude", "period_s", "invert_after_periods"}) {
    if (!design.contains(key)) {
      throw ConfigError(std::string("the multisine design has no '") + key +
                        "'. Fix: pass the dict returned by design_multisine()");
    }
  }
  control::Multisine m;
  m.f_hz = py::cast<Eigen::VectorXd>(design["f_hz"]);
  m.phase_rad = py::cast<Eigen::MatrixXd>(design["phase_rad"]);
  m.amplitude = py::cast<double>(design["amplitude"]);
  m.period_s = py::cast<double>(design["period_s"]);
  m.invert_after_periods = py::cast<int>(design["invert_after_periods"]);
  if (m.phase_rad.rows() != m.f_hz.size()) {
    throw ConfigError("the multisine design has " + std::to_string(m.f_hz.size()) +
                      " frequencies but " + std::to_string(m.phase_rad.rows()) +
                      " rows of phases. Fix: pass the dict returned by design_multisine()");
  }
  return m;
}

}  // namespace

void bind_control(pybind11::module_& m) {
  m.def(
      "zero_order_hold",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double Ts) {
        const control::DiscreteSystem d = control::zero_order_hold({A, B}, Ts);
        return py::make_tuple(d.F, d.G);
      },
      py::arg("A"), py::arg("B"), py::arg("Ts"),
      "Zero-order-hold discretisation (F, G) of dx/dt = A x + B u with step Ts [s]; as "
      "scipy.signal.cont2discrete((A, B, C, D), Ts, method='zoh')[:2].");
  m.def("spectral_abscissa", &control::spectral_abscissa, py::arg("A"),
        "Largest real part of the eigenvalues of A (< 0: stable).");
  m.def("spectral_radius", &control::spectral_radius, py::arg("F"),
        "Largest modulus of the eigenvalues of F (< 1: stable).");
  m.def(
      "solve_care",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
         const Eigen::MatrixXd& R) {
        control::CareSolution s;
        {
          py::gil_scoped_release release;  // iterative Schur method
          s = control::solve_care(A, B, Q, R);
        }
        py::dict out;
        out["P"] = s.P;
        out["K"] = s.K;
        out["residual"] = s.residual;
        out["closed_loop_abscissa"] = s.closed_loop_abscissa;
        return make_result("CareSolution", out);
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
      "Stabilising solution of A^T P + P A - P B R^-1 B^T P + Q = 0 (thesis 2.41) by the "
      "Hamiltonian Schur method: dict(P, K = R^-1 B^T P, residual, closed_loop_abscissa); P as "
      "scipy.linalg.solve_continuous_are(A, B, Q, R).");
  m.def(
      "design_multisine",
      [](double f_min_hz, double f_max_hz, int frequencies, double amplitude, double period_s,
         int channels, int invert_after_periods, std::uint64_t seed) {
        control::MultisineOptions o;
        o.f_min_hz = f_min_hz;
        o.f_max_hz = f_max_hz;
        o.frequencies = frequencies;
        o.amplitude = amplitude;
        o.period_s = period_s;
        o.channels = channels;
        o.invert_after_periods = invert_after_periods;
        o.seed = seed;
        control::Multisine design;
        {
          py::gil_scoped_release release;
          design = control::design_multisine(o);
        }
        return make_result("Multisine", multisine_dict(design));
      },
      py::arg("f_min_hz") = 0.05, py::arg("f_max_hz") = 5.0, py::arg("frequencies") = 27,
      py::arg("amplitude") = 10.0, py::arg("period_s") = 0.0, py::arg("channels") = 1,
      py::arg("invert_after_periods") = 0, py::arg("seed") = 1,
      "Log-spaced multisine on the harmonics of 1/period with random phases (thesis 7.3/7.4): "
      "dict(f_hz, phase_rad (K x channels), amplitude, period_s, invert_after_periods).");
  m.def(
      "multisine_sample",
      [](const py::dict& design, const Eigen::VectorXd& t_s) {
        return multisine_from(design).sample(t_s);
      },
      py::arg("design"), py::arg("t"),
      "The multisine of design_multisine() at the times t [s]: N x channels (channels 2... "
      "change sign from invert_after_periods periods on).");
  m.def(
      "lowpass_noise",
      [](Eigen::Index samples, int channels, double sample_time_s, double variance,
         double time_constant_s, double gain, std::uint64_t seed) {
        control::LowpassNoiseOptions o;
        o.variance = variance;
        o.time_constant_s = time_constant_s;
        o.gain = gain;
        std::mt19937_64 rng(seed);
        return control::lowpass_noise(samples, channels, sample_time_s, o, rng);
      },
      py::call_guard<py::gil_scoped_release>(), py::arg("samples"), py::arg("channels"),
      py::arg("sample_time_s"), py::arg("variance") = 5e-3, py::arg("time_constant_s") = 1.0,
      py::arg("gain") = 1.0, py::arg("seed") = 1,
      "White Gaussian noise through gain/(tau s + 1), discretised exactly (thesis 7.3): "
      "samples x channels, starting at 0.");
  m.def(
      "estimate_frf",
      [](const py::array& d, const py::array& T, const py::array& phi, double fs_hz,
         const Eigen::VectorXd& f_hz, Eigen::Index segment_samples, double skip_s,
         const std::vector<double>& settle_after_s) {
        control::FrfOptions o;
        o.skip_s = skip_s;
        o.settle_after_s = settle_after_s;
        const Eigen::MatrixXd d_columns = as_columns(d, "d");
        const Eigen::MatrixXd T_columns = as_columns(T, "T");
        const Eigen::MatrixXd phi_columns = as_columns(phi, "phi");
        control::FrequencyResponse r;
        nlohmann::json json;
        {
          py::gil_scoped_release release;
          r = control::estimate_frf(d_columns, T_columns, phi_columns, fs_hz, f_hz, segment_samples,
                                    o);
          json = control::to_json(r);
        }
        const auto K = static_cast<py::ssize_t>(r.H.size());
        const py::ssize_t n = K > 0 ? static_cast<py::ssize_t>(r.H.front().rows()) : 0;
        py::array_t<std::complex<double>> H({K, n, n});
        auto h = H.mutable_unchecked<3>();
        for (py::ssize_t k = 0; k < K; ++k) {
          const Eigen::MatrixXcd& Hk = r.H[static_cast<std::size_t>(k)];
          for (py::ssize_t i = 0; i < n; ++i) {
            for (py::ssize_t j = 0; j < n; ++j) h(k, i, j) = Hk(i, j);
          }
        }
        py::dict out;
        out["f_hz"] = r.f_hz;
        out["H"] = H;
        out["condition"] = r.condition;
        // The arrays stay NumPy; the scalar shared with mova frf --json comes from its writer.
        out["segments"] = to_python(json.at("segments"));
        return make_result("FrequencyResponse", out, json);
      },
      py::arg("d"), py::arg("T"), py::arg("phi"), py::arg("fs_hz"), py::arg("f_hz"),
      py::arg("segment_samples"), py::arg("skip_s") = 0.0,
      py::arg("settle_after_s") = std::vector<double>{},
      "Joint input-output FRF (thesis 2.44) of the controller T = -H phi from the disturbance "
      "d: Welch csd with a boxcar window of segment_samples, no overlap, nfft = segment; "
      "skip_s [s] leading samples left out, settle_after_s [s] times where the excitation "
      "changes (the segments overlapping one period after each are left out); "
      "a mova.FrequencyResponse (a dict): f_hz (K), H (K x n x n complex), condition (of "
      "S_dphi), segments; to_dict() is mova frf --json without its file keys.");
}

}  // namespace mova::python
