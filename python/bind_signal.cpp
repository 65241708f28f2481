// Python bindings of the signal area: NumPy in, NumPy out; names and defaults follow SciPy.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/signal/butterworth.hpp"
#include "mova/signal/derivative.hpp"
#include "mova/signal/detrend.hpp"
#include "mova/signal/integrate.hpp"
#include "mova/signal/savgol.hpp"
#include "mova/signal/welch.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;
using mova::signal::DetrendType;

signal::WelchOptions welch_options(const std::string& window, Eigen::Index nperseg, double overlap,
                                   Eigen::Index nfft, const std::string& detrend,
                                   const std::string& signal_detrend, const std::string& scaling) {
  signal::WelchOptions o;
  o.window = parse_enum<signal::WindowType>(window);
  o.segment_samples = nperseg;
  o.overlap_fraction = overlap;
  o.nfft = nfft;
  o.segment_detrend = parse_enum<DetrendType>(detrend);
  o.signal_detrend = parse_enum<DetrendType>(signal_detrend);
  o.scaling = parse_enum<signal::SpectralScaling>(scaling);
  return o;
}

// 1-D in → 1-D out, 2-D (N×k) in → column-wise 2-D out. f runs without the GIL (it must not
// touch Python objects).
template <typename F>
py::object columnwise(const Eigen::MatrixXd& x, bool one_dimensional, F&& f) {
  Eigen::MatrixXd y(x.rows(), x.cols());
  {
    py::gil_scoped_release release;
    for (Eigen::Index c = 0; c < x.cols(); ++c) y.col(c) = f(Eigen::VectorXd(x.col(c)));
  }
  if (one_dimensional) return py::cast(Eigen::VectorXd(y.col(0)));
  return py::cast(y);
}

bool is_1d(const py::array& a) { return a.ndim() == 1; }

Eigen::MatrixXd as_matrix(const py::array& a) {
  try {
    if (a.ndim() == 1) return py::cast<Eigen::VectorXd>(a);
    if (a.ndim() == 2) return py::cast<Eigen::MatrixXd>(a);
  } catch (const py::cast_error&) {
    throw ConfigError("expected an array of real numbers, got dtype " +
                      py::str(a.dtype()).cast<std::string>() +
                      ". Fix: convert it, e.g. numpy.asarray(x, dtype=float)");
  }
  throw ConfigError("expected a 1-D array or a 2-D array of N samples × k columns, got " +
                    std::to_string(a.ndim()) + " dimensions. Fix: reshape the array");
}

}  // namespace

void bind_signal(pybind11::module_& m) {
  m.def(
      "detrend",
      [](const py::array& x, const std::string& type, const std::vector<Eigen::Index>& bp) {
        const DetrendType t = parse_enum<DetrendType>(type);
        return columnwise(as_matrix(x), is_1d(x),
                          [&](const Eigen::VectorXd& c) { return signal::detrend(c, t, bp); });
      },
      py::arg("x"), py::arg("type") = "linear", py::arg("bp") = std::vector<Eigen::Index>{},
      "Remove a constant or (piecewise) linear trend; as scipy.signal.detrend (axis 0).");
  m.def(
      "gradient",
      [](const py::array& x, double dt, int edge_order) {
        return columnwise(as_matrix(x), is_1d(x), [&](const Eigen::VectorXd& c) {
          return signal::gradient(c, dt, edge_order);
        });
      },
      py::arg("x"), py::arg("dt"), py::arg("edge_order") = 1,
      "Numerical derivative on a uniform grid [unit/s]; as numpy.gradient(x, dt, axis=0).");
  m.def(
      "gradient_nonuniform",
      [](const Eigen::VectorXd& x, const Eigen::VectorXd& t, int edge_order) {
        return signal::gradient(x, t, edge_order);
      },
      py::call_guard<py::gil_scoped_release>(), py::arg("x"), py::arg("t"),
      py::arg("edge_order") = 1,
      "Numerical derivative at sample times t [s]; as numpy.gradient(x, t).");
  m.def(
      "central_difference",
      [](const py::array& x, double dt) {
        return columnwise(as_matrix(x), is_1d(x), [&](const Eigen::VectorXd& c) {
          return Eigen::VectorXd(signal::central_difference(c, dt).col(0));
        });
      },
      py::arg("x"), py::arg("dt"), "Thesis (6.8) symmetric difference, one-sided at the ends.");
  m.def(
      "double_integrate",
      [](const py::array& a, double dt) {
        const bool one = is_1d(a);
        const Eigen::MatrixXd acc = as_matrix(a);
        signal::DoubleIntegral r;
        {
          py::gil_scoped_release release;
          r = signal::double_integrate(acc, dt);
        }
        if (one) {
          return py::make_tuple(Eigen::VectorXd(r.velocity.col(0)),
                                Eigen::VectorXd(r.position.col(0)));
        }
        return py::make_tuple(r.velocity, r.position);
      },
      py::arg("acc"), py::arg("dt"),
      "Thesis (8.5)-(8.6): (velocity, position) from acceleration, both zero at sample 0.");
  m.def(
      "cumulative_trapezoid",
      [](const py::array& x, double dt) {
        return columnwise(as_matrix(x), is_1d(x), [&](const Eigen::VectorXd& c) {
          return signal::cumulative_trapezoid(c, dt);
        });
      },
      py::arg("x"), py::arg("dt"),
      "As scipy.integrate.cumulative_trapezoid(x, dx=dt, initial=0, axis=0).");
  m.def(
      "trapezoid",
      [](const Eigen::VectorXd& y, const Eigen::VectorXd& x) { return signal::trapezoid(y, x); },
      py::arg("y"), py::arg("x"), "As numpy.trapz(y, x).");
  m.def(
      "savgol_filter",
      [](const py::array& x, int window_length, int polyorder, int deriv, double delta,
         const std::string& mode) {
        signal::SavgolOptions o;
        o.window_length = window_length;
        o.polyorder = polyorder;
        o.deriv = deriv;
        o.delta_s = delta;
        o.mode = parse_enum<signal::SavgolMode>(mode);
        const signal::SavitzkyGolay filter(o);
        return columnwise(as_matrix(x), is_1d(x),
                          [&](const Eigen::VectorXd& c) { return filter.apply(c); });
      },
      py::arg("x"), py::arg("window_length"), py::arg("polyorder"), py::arg("deriv") = 0,
      py::arg("delta") = 1.0, py::arg("mode") = "interp",
      "As scipy.signal.savgol_filter(x, window_length, polyorder, deriv, delta, axis=0, mode).");
  m.def(
      "butterworth",
      [](int order, double cutoff_hz, double fs_hz, bool highpass) {
        // Row-major, so that the array is C-contiguous as scipy.signal.sosfilt requires.
        using RowMajorSos = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
        return RowMajorSos(signal::butterworth(order, cutoff_hz, fs_hz, highpass));
      },
      py::arg("order"), py::arg("cutoff_hz"), py::arg("fs_hz"), py::arg("highpass") = false,
      "Butterworth low-/high-pass in second-order sections (n_sections x 6, rows [b0 b1 b2 a0 "
      "a1 a2]); as scipy.signal.butter(order, cutoff_hz, btype, fs=fs_hz, output='sos').");
  m.def(
      "sosfiltfilt",
      [](const Eigen::MatrixXd& sos, const py::array& x) {
        if (sos.cols() != 6) {
          throw ConfigError("sos must have 6 columns [b0 b1 b2 a0 a1 a2], got " +
                            std::to_string(sos.cols()) +
                            ". Fix: pass the array returned by butterworth()");
        }
        const Eigen::MatrixXd samples = as_matrix(x);
        Eigen::MatrixXd y;
        {
          py::gil_scoped_release release;
          y = signal::sosfiltfilt(signal::Sos(sos), samples);
        }
        if (is_1d(x)) return py::cast(Eigen::VectorXd(y.col(0)));
        return py::cast(y);
      },
      py::arg("sos"), py::arg("x"),
      "Zero-phase forward-backward filtering of x (1-D, or N x k column-wise); as "
      "scipy.signal.sosfiltfilt(sos, x, axis=0) with its defaults (odd padding).");
  m.def(
      "welch",
      [](const Eigen::VectorXd& x, double fs, const std::string& window, Eigen::Index nperseg,
         double overlap, Eigen::Index nfft, const std::string& detrend,
         const std::string& signal_detrend, const std::string& scaling) {
        const signal::WelchOptions o =
            welch_options(window, nperseg, overlap, nfft, detrend, signal_detrend, scaling);
        signal::PowerSpectrum r;
        {
          py::gil_scoped_release release;
          r = signal::welch(x, fs, o);
        }
        return py::make_tuple(r.f_hz, r.psd);
      },
      py::arg("x"), py::arg("fs"), py::arg("window") = "hamming_symmetric", py::arg("nperseg") = 0,
      py::arg("overlap") = 0.5, py::arg("nfft") = 0, py::arg("detrend") = "none",
      py::arg("signal_detrend") = "none", py::arg("scaling") = "density",
      "Welch PSD (f [Hz], P); defaults are MATLAB pwelch's (docs/tremor.md).");
  m.def(
      "csd",
      [](const Eigen::VectorXd& x, const Eigen::VectorXd& y, double fs, const std::string& window,
         Eigen::Index nperseg, double overlap, Eigen::Index nfft, const std::string& detrend,
         const std::string& signal_detrend, const std::string& scaling) {
        const signal::WelchOptions o =
            welch_options(window, nperseg, overlap, nfft, detrend, signal_detrend, scaling);
        signal::CrossSpectrum r;
        {
          py::gil_scoped_release release;
          r = signal::csd(x, y, fs, o);
        }
        return py::make_tuple(r.f_hz, r.csd);
      },
      py::arg("x"), py::arg("y"), py::arg("fs"), py::arg("window") = "hamming_symmetric",
      py::arg("nperseg") = 0, py::arg("overlap") = 0.5, py::arg("nfft") = 0,
      py::arg("detrend") = "none", py::arg("signal_detrend") = "none",
      py::arg("scaling") = "density", "Welch cross spectral density (f [Hz], S_xy = E[conj(X)Y]).");
  m.def(
      "make_window",
      [](const std::string& window, Eigen::Index n) {
        return signal::make_window(parse_enum<signal::WindowType>(window), n);
      },
      py::arg("window"), py::arg("n"), "The segment window of the given name and length.");
  m.def("band_power", &signal::band_power, py::arg("f"), py::arg("psd"), py::arg("f_lo"),
        py::arg("f_hi"), "Thesis (8.1): numpy.trapz of psd over f_lo <= f <= f_hi.");
  m.def("dominant_frequency", &signal::dominant_frequency, py::arg("f"), py::arg("psd"),
        py::arg("f_lo"), py::arg("f_hi"), "Thesis (8.2): argmax of psd over f_lo <= f <= f_hi.");
}

}  // namespace mova::python
