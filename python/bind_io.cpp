// mova.read_recording / mova.write_recording_csv / timing helpers, and the mapping of
// mova::Error to the Python exception mova.Error (a ValueError) for every area's bindings.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <regex>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "mova/io/timing_json.hpp"
#include "mova/io/writer.hpp"
#include "options_binding.hpp"
#include "result.hpp"

namespace py = pybind11;

namespace mova::python {

namespace {
// Each sensor stream's own time stamps (phone exports), as {sensor, source, t_s} namespaces.
py::list streams_list(const Recording& recording) {
  const py::object simple_namespace = py::module_::import("types").attr("SimpleNamespace");
  py::list streams;
  for (const SensorStream& stream : recording.streams) {
    streams.append(simple_namespace(py::arg("sensor") = stream.sensor,
                                    py::arg("source") = stream.source,
                                    py::arg("t_s") = stream.t_s));
  }
  return streams;
}
}  // namespace

py::object to_namespace(const Recording& recording) {
  const py::object simple_namespace = py::module_::import("types").attr("SimpleNamespace");
  // A SimpleNamespace too (attribute access, from_object), with to_pandas().
  const py::object recording_class = py::module_::import("mova._results").attr("Recording");
  py::list imus;
  for (const ImuSamples& imu : recording.imus) {
    imus.append(simple_namespace(
        py::arg("acc") = imu.has_acc() ? py::cast(Eigen::MatrixXd(imu.acc)) : py::none(),
        py::arg("gyr") = imu.has_gyr() ? py::cast(Eigen::MatrixXd(imu.gyr)) : py::none(),
        py::arg("mag") = imu.has_mag() ? py::cast(Eigen::MatrixXd(imu.mag)) : py::none(),
        py::arg("acc_unit") = std::string(enum_name(imu.acc_unit)),
        py::arg("gyr_unit") = std::string(enum_name(imu.gyr_unit)),
        py::arg("mag_unit") = std::string(enum_name(imu.mag_unit))));
  }
  py::dict extra;
  for (const ExtraColumn& column : recording.extra) extra[py::str(column.name)] = column.values;
  const py::object first = imus.empty() ? py::none() : py::object(imus[0]);
  auto from_first = [&](const char* name) {
    return first.is_none() ? py::none() : py::object(first.attr(name));
  };
  return recording_class(py::arg("t_s") = recording.t_s, py::arg("acc") = from_first("acc"),
                         py::arg("gyr") = from_first("gyr"), py::arg("mag") = from_first("mag"),
                         py::arg("imus") = imus, py::arg("extra") = extra,
                         py::arg("nominal_rate_hz") = recording.nominal_rate_hz,
                         py::arg("resampled") = recording.resampled,
                         py::arg("source") = recording.provenance.source,
                         py::arg("format") = recording.provenance.format,
                         py::arg("notes") = with_python_names(recording.provenance.notes),
                         py::arg("time_from_file") = recording.provenance.time_from_file,
                         py::arg("streams") = streams_list(recording));
}

namespace {

// value as a T (an Eigen array), or a mova.Error saying what `what` must be.
template <class T>
T array_value(const py::handle& value, const std::string& what, const char* expected) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw ConfigError(what + " must be " + expected + ", got " +
                      py::type::handle_of(value).attr("__name__").cast<std::string>() + " " +
                      py::repr(value).cast<std::string>().substr(0, 60));
  }
}

Samples3 to_samples(const py::handle& value, Eigen::Index n, const char* what) {
  if (value.is_none()) return {};
  const auto matrix = array_value<Eigen::MatrixXd>(value, what, "an (N, 3) array of numbers");
  if (matrix.cols() != 3 || matrix.rows() != n) {
    throw ConfigError(std::string(what) +
                      " must be an N×3 array with N = len(t_s) = " + std::to_string(n) + ", got " +
                      std::to_string(matrix.rows()) + "×" + std::to_string(matrix.cols()));
  }
  return matrix;
}

}  // namespace

// Accepts what read_recording returned, or any object with t_s and acc/gyr/mag (or imus) and
// optionally extra (dict name → array) and *_unit strings.
Recording from_object(const py::object& object) {
  Recording recording;
  py::object t_s;
  try {
    t_s = object.attr("t_s");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_AttributeError)) throw;  // the object's own error, as it is
    throw ConfigError("the recording (a " +
                      py::type::handle_of(object).attr("__name__").cast<std::string>() +
                      ") has no t_s. Fix: pass what read_recording returns, or an object with "
                      "t_s (N,) [s] and acc, gyr, mag (N, 3) arrays");
  }
  recording.t_s = array_value<Eigen::VectorXd>(t_s, "t_s", "a 1-D array of time stamps [s]");
  const Eigen::Index n = recording.t_s.size();
  // A sensor may be NaN (a gap of its own stream); a time stamp never is.
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!std::isfinite(recording.t_s(k))) {
      throw ConfigError("t_s[" + std::to_string(k) + "] = " + std::to_string(recording.t_s(k)) +
                        " is not a finite time stamp. Fix: drop that sample (or give its time)");
    }
  }
  auto get = [](const py::handle& o, const char* name) {
    return py::hasattr(o, name) ? py::object(o.attr(name)) : py::object(py::none());
  };
  std::vector<py::object> imus;
  if (const py::object list = get(object, "imus"); !list.is_none()) {
    for (const py::handle item : list) imus.push_back(py::reinterpret_borrow<py::object>(item));
  }
  if (imus.empty()) imus.push_back(object);
  for (std::size_t i = 0; i < imus.size(); ++i) {
    const py::object& item = imus[i];
    // The first sensor is the recording's own acc, gyr, mag (and units, when set there):
    // `rec.acc = calibrated` or `rec.mag = None` is what gets analysed, whatever imus[0] holds.
    auto first_or_item = [&](const char* name) {
      return i == 0 && py::hasattr(object, name) ? py::object(object.attr(name)) : get(item, name);
    };
    const std::string prefix = i == 0 ? "" : "imus[" + std::to_string(i) + "].";
    ImuSamples imu;
    imu.acc = to_samples(first_or_item("acc"), n, (prefix + "acc").c_str());
    imu.gyr = to_samples(first_or_item("gyr"), n, (prefix + "gyr").c_str());
    imu.mag = to_samples(first_or_item("mag"), n, (prefix + "mag").c_str());
    // Only the stored units: a recording holds SI values or raw counts / arbitrary units, so
    // any other unit string (e.g. "g") would silently mislabel the numbers.
    auto unit = [&](const char* name, std::string_view physical, std::string_view raw) {
      const py::object value = first_or_item(name);
      if (value.is_none()) return false;
      const auto text = value.cast<std::string>();
      if (text == raw) return true;
      if (text == physical) return false;
      throw ConfigError(std::string(name) + " = '" + text + "' is not a stored unit; use '" +
                        std::string(physical) + "' or '" + std::string(raw) +
                        "' (convert the values first, e.g. g × 9.80665 → m_s2)");
    };
    if (unit("acc_unit", enum_name(AccUnit::kMetersPerSecond2), enum_name(AccUnit::kCounts)))
      imu.acc_unit = AccUnit::kCounts;
    if (unit("gyr_unit", enum_name(GyrUnit::kRadPerSecond), enum_name(GyrUnit::kCounts)))
      imu.gyr_unit = GyrUnit::kCounts;
    if (unit("mag_unit", enum_name(MagUnit::kMicroTesla), enum_name(MagUnit::kArbitrary)))
      imu.mag_unit = MagUnit::kArbitrary;
    if (imu.has_acc() || imu.has_gyr() || imu.has_mag()) recording.imus.push_back(std::move(imu));
  }
  // Where it came from, so that reports and messages name the file as the CLI's do.
  for (const auto& [name, field] : {std::pair{"source", &recording.provenance.source},
                                    std::pair{"format", &recording.provenance.format}}) {
    if (const py::object value = get(object, name); py::isinstance<py::str>(value)) {
      *field = value.cast<std::string>();
    }
  }
  if (const py::object streams = get(object, "streams"); !streams.is_none()) {
    for (const py::handle item : streams) {
      recording.streams.push_back(SensorStream{item.attr("sensor").cast<std::string>(),
                                               item.attr("source").cast<std::string>(),
                                               item.attr("t_s").cast<Eigen::VectorXd>()});
    }
  }
  if (const py::object extra = get(object, "extra"); !extra.is_none()) {
    for (const auto& [name, values] : extra.cast<py::dict>()) {
      const auto column_name = py::str(name).cast<std::string>();
      ExtraColumn column{column_name,
                         array_value<Eigen::VectorXd>(values, "extra['" + column_name + "']",
                                                      "a 1-D array of numbers")};
      if (column.values.size() != n) {
        throw ConfigError(
            "extra['" + column.name + "'] has " + std::to_string(column.values.size()) +
            " values, len(t_s) = " + std::to_string(n) + "; give one value per time stamp");
      }
      recording.extra.push_back(std::move(column));
    }
  }
  return recording;
}

std::string with_python_names(std::string message) {
  // Library messages name an option by its member ("ReadOptions::rate_hz") and a function by
  // its area ("io::split"); from Python the option is the keyword of the same name ("rate_hz")
  // and the function mova's ("mova.split"), except where this table says otherwise. The CLI's
  // table is kFlagOfMember (apps/mova/report.cpp).
  static constexpr std::pair<std::string_view, std::string_view> kPythonName[] = {
      {"IdentificationOptions::basis_functions", "M"},
      {"sysid::simulate(init)", "init"},
      {"AccCalibrationOptions::initial_rest empty", "stationary=None"},
      {"AccCalibrationOptions::initial_rest", "stationary"},
      {"AccCalibrationOptions::initialise_from_poses = true", "from_identity=False"},
      {"TremorOptions::cycle_ranges", "cycles"},
      {"BootstrapOptions::resamples", "bootstrap"},
      {"TremorOptions::resample_rate_hz", "rate_hz"},
      {"ArxOrders::na", "na"},
      {"ArxOrders::nb", "nb"},
      {"SpectralOptions::band_high_hz", "band"},
      {"io::analyse_timing", "mova.timing_report"},
      {"core::estimate_gyroscope_bias", "mova.gyroscope_bias"},
  };
  for (const auto& [member, name] : kPythonName) {
    for (std::size_t at = message.find(member); at != std::string::npos;
         at = message.find(member, at + name.size())) {
      message.replace(at, member.size(), name);
    }
  }
  static const std::regex assignment(R"(\b[A-Z][A-Za-z]*Options::([a-z_0-9]+) = ([a-z_0-9]+))");
  message = std::regex_replace(message, assignment, "$1='$2'");
  static const std::regex option(R"(\b[A-Z][A-Za-z]*Options::([a-z_0-9]+))");
  static const std::regex function(
      R"(\b(?:io|core|calibration|orientation|joint|sim|sysid|tremor)::([a-z_0-9]+))");
  return std::regex_replace(std::regex_replace(message, option, "$1"), function, "mova.$1");
}

std::vector<std::string> with_python_names(const std::vector<std::string>& messages) {
  std::vector<std::string> out;
  out.reserve(messages.size());
  for (const std::string& m : messages) out.push_back(with_python_names(m));
  return out;
}

void bind_io(pybind11::module_& m) {
  // mova.Error: every mova::Error (InputError, ConfigError, …) raised from any binding, with
  // the options named as Python names them.
  static py::exception<Error> error_type(m, "Error", PyExc_ValueError);
  // mova.ArgumentError: an argument of the wrong type (pybind11's "incompatible function
  // arguments", a failed cast); both a mova.Error and a TypeError, so that either catches it.
  // Never freed: the translator may run until the interpreter's last call.
  static PyObject* const argument_error = PyErr_NewExceptionWithDoc(
      "mova.ArgumentError",
      "An argument of the wrong type or shape: a mova.Error (ValueError) and a TypeError.",
      py::make_tuple(error_type, py::handle(PyExc_TypeError)).ptr(), nullptr);
  if (argument_error == nullptr) throw py::error_already_set();
  m.attr("ArgumentError") = py::handle(argument_error);
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const Error& e) {
      PyErr_SetString(error_type.ptr(), with_python_names(e.what()).c_str());
    } catch (const py::cast_error& e) {
      PyErr_SetString(argument_error, e.what());
    }
  });

  OptionsClass<io::ReadOptions>(m, "ReadOptions",
                                "Options of read_recording (the CLI's input flags), SI units")
      .field("rename", &io::ReadOptions::rename,
             "{column name in the file: mova's name}, e.g. {'ax': 'acc_x_m_s2'}")
      .field("acc_unit", &io::ReadOptions::acc_unit,
             "unit of the accelerometer columns when their names do not say it (m_s2, g, "
             "counts)")
      .field("gyr_unit", &io::ReadOptions::gyr_unit, "gyroscope unit (rad_s, deg_s, counts)")
      .field("mag_unit", &io::ReadOptions::mag_unit, "magnetometer unit (uT, nT, mG, au)")
      .field("rate_hz", &io::ReadOptions::rate_hz,
             "[Hz] the rate of a file without time column, or the resampling rate; 0: none")
      .field("resample", &io::ReadOptions::resample,
             "interpolate onto t0 + k / rate_hz (or the median rate rounded to 1 Hz)")
      .field("allow_gaps", &io::ReadOptions::allow_gaps,
             "keep a recording with gaps (steps over max_gap_periods)")
      .field("max_gap_periods", &io::ReadOptions::max_gap_periods,
             "[median sample periods] longest accepted step, > 1")
      .field("from_s", &io::ReadOptions::from_s, "[s] keep t >= from_s")
      .field("to_s", &io::ReadOptions::to_s, "[s] keep t <= to_s")
      .field("delimiter", &io::ReadOptions::delimiter,
             "one character; '\\0': ',' unless the header has only ';' or tab")
      .field("decimal_comma", &io::ReadOptions::decimal_comma, "numbers written 1,5")
      .field("max_decompressed_bytes", &io::ReadOptions::max_decompressed_bytes,
             "[bytes] largest .csv.gz content read (default 2 GiB)")
      .field("max_cell_bytes", &io::ReadOptions::max_cell_bytes,
             "[bytes] longest field (default 1 MiB)")
      .field("accept_linear_acceleration", &io::ReadOptions::accept_linear_acceleration,
             "read gravity-removed acceleration as the extra columns linear_acc_*")
      .finish();

  m.def(
      "read_recording",
      [](const std::filesystem::path& path, const py::object& options, const py::kwargs& kwargs) {
        const auto o = options_from<io::ReadOptions>(options, kwargs);
        Recording recording;
        {
          py::gil_scoped_release release;  // parsing, gzip: seconds for long recordings
          recording = io::read_recording(path, o);
        }
        return to_namespace(recording);
      },
      py::arg("path"), py::arg("options") = py::none(),
      "Read a .csv/.csv.gz file or a phyphox / Sensor Logger export folder.\n\n"
      "options: a ReadOptions or None; keywords change members of it: rename (dict), acc_unit, "
      "gyr_unit, mag_unit, rate_hz [Hz],\n"
      "resample (onto t0 + k / rate_hz, or the median rate rounded to 1 Hz), allow_gaps,\n"
      "max_gap_periods, delimiter, decimal_comma, max_decompressed_bytes (default 2 GiB),\n"
      "max_cell_bytes (default 1 MiB), from_s and to_s [s] (keep from_s <= t <= to_s),\n"
      "accept_linear_acceleration. An unknown keyword is a mova.Error naming the valid ones.\n"
      "Returns a mova.Recording (a types.SimpleNamespace with to_pandas()): t_s (N,) [s];\n"
      "acc, gyr, mag (N, 3) of the first IMU in m/s², rad/s, µT (or None); imus (list, one per\n"
      "sensor, with *_unit); extra (dict name -> (N,)); nominal_rate_hz, resampled, source,\n"
      "format, notes; time_from_file (False when the file has no time column and t_s was made\n"
      "from rate_hz). Raises mova.Error on bad input.");
  m.def(
      "write_recording_csv",
      [](const std::filesystem::path& path, const py::object& recording) {
        const Recording rec = from_object(recording);
        py::gil_scoped_release release;
        io::write_recording_csv(path, rec);
      },
      py::arg("path"), py::arg("recording"),
      "Write a recording (as returned by read_recording, or any object with t_s and acc/gyr/mag\n"
      "arrays and an optional extra dict) as CSV, atomically; read_recording reads it back "
      "exactly.");
  m.def(
      "resample",
      [](const py::object& recording, double rate_hz) {
        const Recording rec = from_object(recording);
        Recording out;
        {
          py::gil_scoped_release release;
          out = io::resample(rec, rate_hz);
        }
        return to_namespace(out);
      },
      py::arg("recording"), py::arg("rate_hz"),
      "Linear interpolation of all channels and extra columns onto t0 + k / rate_hz.");
  m.def(
      "timing_report",
      [](const py::object& recording, double gap_periods) {
        io::TimingOptions options;
        options.gap_periods = gap_periods;
        const Recording rec = from_object(recording);
        io::TimingReport report;
        nlohmann::json json;
        {
          py::gil_scoped_release release;
          report = io::analyse_timing(rec, options);
          json = io::to_json(report);
        }
        auto gaps_list = [](const std::vector<io::TimeGap>& gaps) {
          py::list list;
          for (const io::TimeGap& gap : gaps) {
            list.append(py::dict(py::arg("sample") = gap.sample, py::arg("begin_s") = gap.begin_s,
                                 py::arg("end_s") = gap.end_s,
                                 py::arg("duration_s") = gap.duration_s));
          }
          return list;
        };
        py::list streams;
        for (const io::StreamTiming& s : report.streams) {
          streams.append(py::dict(
              py::arg("sensor") = s.sensor, py::arg("source") = s.source,
              py::arg("samples") = s.samples, py::arg("median_rate_hz") = s.median_rate_hz,
              py::arg("regular") = s.regular, py::arg("longest_gap_s") = s.longest_gap_s(),
              py::arg("total_gap_s") = s.total_gap_s(), py::arg("gaps") = gaps_list(s.gaps)));
        }
        return make_result(
            "TimingReport",
            py::dict(py::arg("samples") = report.samples,
                     py::arg("median_rate_hz") = report.median_rate_hz,
                     py::arg("regular") = report.regular, py::arg("gaps") = gaps_list(report.gaps),
                     py::arg("streams") = streams),
            json);
      },
      py::arg("recording"), py::arg("gap_periods") = io::TimingOptions{}.gap_periods,
      "Timing of the recording's common time stamps and of each sensor stream (phone exports):\n"
      "rate, regularity and gaps (steps longer than gap_periods median periods), as a\n"
      "mova.TimingReport (a dict: samples, median_rate_hz, regular, gaps, streams); to_dict()\n"
      "is the \"timing\" block of mova info --json.");
  m.def(
      "crop",
      [](const py::object& recording, double from_s, double to_s) {
        const Recording rec = from_object(recording);
        Recording out;
        {
          py::gil_scoped_release release;
          out = io::crop(rec, from_s, to_s);
        }
        return to_namespace(out);
      },
      py::arg("recording"), py::arg("from_s"), py::arg("to_s"),
      "The samples with from_s <= t <= to_s [s] (sensor streams too).");
  m.def(
      "drop_incomplete_samples",
      [](const py::object& recording) {
        const Recording rec = from_object(recording);
        Recording out;
        {
          py::gil_scoped_release release;
          out = io::drop_incomplete_samples(rec);
        }
        return to_namespace(out);
      },
      py::arg("recording"),
      "Leave out the samples in which a sensor is NaN (inside a gap of its own stream).");
  m.def(
      "split",
      [](const py::object& recording, bool at_gaps, double every_s, Eigen::Index min_samples) {
        io::SplitOptions options;
        options.at_gaps = at_gaps;
        options.every_s = every_s;
        options.min_samples = min_samples;
        const Recording rec = from_object(recording);
        std::vector<Recording> pieces;
        {
          py::gil_scoped_release release;
          pieces = io::split(rec, options);
        }
        py::list out;
        for (const Recording& piece : pieces) out.append(to_namespace(piece));
        return out;
      },
      py::arg("recording"), py::arg("at_gaps") = true, py::arg("every_s") = 0.0,
      py::arg("min_samples") = 2,
      "Contiguous pieces of a recording: cut at every gap of any sensor (samples inside a\n"
      "sensor's gap left out) and/or every every_s seconds; a list of recordings.");
  m.def(
      "default_resample_rate_hz",
      [](const Eigen::VectorXd& t_s) {
        Recording recording;
        recording.t_s = t_s;
        return io::default_resample_rate_hz(recording);
      },
      py::arg("t_s"),
      "The median rate of the time stamps t_s [s] (at least 2, strictly increasing), rounded to "
      "1 Hz.");
}

}  // namespace mova::python
