// mova identify: an ARX or LAVA model ŷ(t) = Θ φ(t) + Z γ(t) (Paper III (7.2)–(7.5)) from one or
// more training tables, validated by free-run simulation (7.6)–(7.9); mova simulate-model: the
// free run of a saved model on new data.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/sysid/metrics.hpp"
#include "mova/sysid/metrics_json.hpp"
#include "mova/sysid/model.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

// Column names from an option, empty items dropped ("u," is "u").
std::vector<std::string> column_names(const std::string& list) {
  std::vector<std::string> out = split_commas(list);
  std::erase(out, std::string());
  return out;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// A half-open 0-based range of data rows, "FROM:TO"; either end may be left out.
struct RowRange {
  std::optional<Index> from;
  std::optional<Index> to;
};

RowRange parse_rows(const std::string& text, const char* option) {
  RowRange r;
  if (text.empty()) return r;
  const auto bad = [&] {
    return ConfigError(std::string(option) + " '" + text +
                       "' is not a row range FROM:TO (0-based data rows, TO excluded). Fix: "
                       "e.g. " +
                       option + " 40650:105712");
  };
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw bad();
  const auto number = [&](const std::string& part) -> std::optional<Index> {
    if (part.empty()) return std::nullopt;
    if (!std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        part.size() > 15) {
      throw bad();
    }
    return static_cast<Index>(std::stoll(part));
  };
  r.from = number(text.substr(0, colon));
  r.to = number(text.substr(colon + 1));
  return r;
}

// One table: the file's samples, the rows chosen from it and the model's columns over them.
struct Table {
  std::string file;
  Recording rec;
  Index from = 0;  // first data row used
  Index to = 0;    // one past the last
  MatrixXd input;
  MatrixXd output;
  bool has_time = false;

  [[nodiscard]] Index rows() const { return to - from; }
  // The file line of data row `row` (header line 1).
  [[nodiscard]] std::int64_t line(Index row) const { return 2 + from + row; }
};

MatrixXd columns(const Table& t, const std::vector<std::string>& names, const char* role,
                 const std::string& fix) {
  MatrixXd out(t.rows(), static_cast<Index>(names.size()));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const ExtraColumn* col = t.rec.find_extra(names[c]);
    if (col == nullptr) {
      std::vector<std::string> have;
      for (const ExtraColumn& e : t.rec.extra) have.push_back(e.name);
      Location where;
      where.file = t.file;
      where.column_name = names[c];
      throw InputError("no " + std::string(role) + " column '" + names[c] + "'; the file has " +
                           (have.empty() ? std::string("no data columns") : joined(have)),
                       where, fix);
    }
    out.col(static_cast<Index>(c)) = col->values.segment(t.from, t.rows());
  }
  // Every value must be a number: the message names the line and the column.
  for (Index c = 0; c < out.cols(); ++c) {
    for (Index r = 0; r < out.rows(); ++r) {
      if (!std::isfinite(out(r, c))) {
        Location where;
        where.file = t.file;
        where.line = t.line(r);
        where.column_name = names[static_cast<std::size_t>(c)];
        where.sample = t.from + r;
        std::ostringstream value;
        value << out(r, c);
        throw InputError(
            "the " + std::string(role) + " value is not a number (" + value.str() + ")", where,
            "fill or remove the line (a gap or a sensor dropout), or choose rows "
            "without it (--train-rows / --validate-rows FROM:TO)");
      }
    }
  }
  return out;
}

// Reads `path`; a file without a time column is read at `rate_hz`, or at 1 Hz when none was
// given (the model works on samples, so time does not matter).
Table read_table(const std::filesystem::path& path, double rate_hz, const RowRange& range,
                 const char* rows_option) {
  io::ReadOptions options;
  options.rate_hz = rate_hz > 0 ? rate_hz : 1.0;
  Table t;
  t.file = path.string();
  t.rec = io::read_recording(path, options);
  t.has_time = t.rec.provenance.time_from_file;
  const Index n = t.rec.size();
  t.from = range.from.value_or(0);
  t.to = range.to.value_or(n);
  if (t.from >= t.to || t.to > n) {
    throw ConfigError(std::string(rows_option) + " " + std::to_string(t.from) + ":" +
                      std::to_string(t.to) + " is not a range of rows of " + t.file +
                      ", which has " + std::to_string(n) + " data rows (0 to " + std::to_string(n) +
                      "). Fix: give FROM < TO <= " + std::to_string(n));
  }
  return t;
}

// Rows [from, to) of a recording.
Recording slice(const Recording& rec, Index from, Index to) {
  const Index n = to - from;
  Recording out;
  out.t_s = rec.t_s.segment(from, n);
  out.nominal_rate_hz = rec.nominal_rate_hz;
  out.resampled = rec.resampled;
  out.provenance = rec.provenance;
  for (const ImuSamples& imu : rec.imus) {
    ImuSamples s = imu;
    if (imu.has_acc()) s.acc = imu.acc.middleRows(from, n);
    if (imu.has_gyr()) s.gyr = imu.gyr.middleRows(from, n);
    if (imu.has_mag()) s.mag = imu.mag.middleRows(from, n);
    out.imus.push_back(std::move(s));
  }
  for (const ExtraColumn& c : rec.extra) out.extra.push_back({c.name, c.values.segment(from, n)});
  return out;
}

// The validation file's rows with <output>_sim and <output>_pred (when given) added; columns of
// those names from an earlier run are replaced.
void stage_responses(OutputFiles& files, const std::filesystem::path& path, const Table& t,
                     const std::vector<std::string>& outputs, const MatrixXd& sim,
                     const MatrixXd* pred) {
  Recording rec = slice(t.rec, t.from, t.to);
  std::vector<std::string> added;
  for (const std::string& name : outputs) {
    added.push_back(name + "_sim");
    if (pred != nullptr) added.push_back(name + "_pred");
  }
  std::erase_if(rec.extra, [&](const ExtraColumn& c) {
    return std::find(added.begin(), added.end(), c.name) != added.end();
  });
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto c = static_cast<Index>(i);
    rec.extra.push_back({outputs[i] + "_sim", sim.col(c)});
    if (pred != nullptr) rec.extra.push_back({outputs[i] + "_pred", pred->col(c)});
  }
  // Rows before init are the measured outputs, the rest the model's: all finite unless the
  // model diverged (which the commands refuse before this).
  files.stage_recording(path, rec, "the model is unstable on these data", added);
}

// RMSE and FIT over rows [init, N) of a response that stayed finite.
sysid::FitMetrics response_metrics(const MatrixXd& measured, const sysid::ModelResponse& r) {
  const Index n = measured.rows() - r.init;
  const MatrixXd truth = measured.bottomRows(n);
  const MatrixXd estimate = r.output.bottomRows(n);
  return sysid::fit_metrics(truth, estimate);
}

// A column named twice, or both an input and an output (which would let the model read the
// value it is to predict), is a usage error.
void require_distinct_columns(const std::vector<std::string>& inputs,
                              const std::vector<std::string>& outputs) {
  std::vector<std::string> all = inputs;
  all.insert(all.end(), outputs.begin(), outputs.end());
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t k = i + 1; k < all.size(); ++k)
      if (all[i] == all[k])
        throw ConfigError("the column '" + all[i] + "' is named twice in --input/--output" +
                          (i < inputs.size() && k >= inputs.size()
                               ? " (as an input and as an output: the model would read the "
                                 "value it is to predict)"
                               : std::string()) +
                          ". Fix: name each column once");
}

// The files a command writes must differ from one another and from the files it reads.
std::string divergence_message(const Table& t, const sysid::ModelResponse& sim,
                               const std::string& wrote) {
  return "the free-run simulation diverged: the simulated output stopped being finite at "
         "sample " +
         std::to_string(sim.diverged_at) + " of the validation data (" + t.file + " line " +
         std::to_string(t.line(sim.diverged_at)) + "), so the model is unstable in free run" +
         wrote +
         ". Identify it again with lower orders (--na, --nb), the linear model (--basis "
         "none), fewer basis functions (--M), a larger --domain-scale, or more (and more "
         "varied) training data";
}

void warn_clamped(const sysid::ModelResponse& r, Index samples) {
  if (r.clamped > 0) {
    std::cerr << "mova: warning: " << r.clamped << " of " << samples
              << " validation samples had a latent variable outside the basis domain (clamped "
                 "to its edge)\n";
  }
}

// FIT (7.9) divides by the output's spread: undefined (null in the JSON) when it does not vary.
std::string fit_text(double fit_pct) {
  return std::isfinite(fit_pct) ? fixed(fit_pct, 2) + " %"
                                : std::string("undefined (the output does not vary)");
}

void print_metrics(const std::vector<std::string>& names, const sysid::FitMetrics* free_run,
                   const sysid::FitMetrics* one_step) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto c = static_cast<Index>(i);
    std::cout << "    " << names[i] << ":";
    if (free_run != nullptr) {
      std::cout << " free run RMSE " << free_run->rmse(c) << ", FIT "
                << fit_text(free_run->fit_pct(c));
    }
    if (one_step != nullptr) {
      std::cout << (free_run != nullptr ? ";" : "") << " one step RMSE " << one_step->rmse(c)
                << ", FIT " << fit_text(one_step->fit_pct(c));
    }
    std::cout << "\n";
  }
}

// ---------------------------------------------------------------------------------------------

constexpr const char* kNameFix =
    "name the columns with --input and --output as in the file's header (comma separated), "
    "or add the column to every file";

struct IdentifyCommand {
  std::vector<std::filesystem::path> train;
  std::optional<std::filesystem::path> validate;
  std::string inputs;
  std::string outputs;
  int na = 0;
  int nb = 0;
  int nk = 0;
  int latent_lags = 1;
  int functions = 3;
  std::string basis = "laplace";
  Index init = 50;
  double domain_scale = 1.3;
  int sweeps = 3;
  std::string train_rows;
  std::string validate_rows;
  double rate_hz = 0;
  std::optional<std::filesystem::path> json_path;
  std::optional<std::filesystem::path> sim_path;

  // The columns the model uses, by name.
  struct ColumnNames {
    std::vector<std::string> inputs;
    std::vector<std::string> outputs;
  };

  // The training and validation tables, read and cut to their rows and columns.
  struct Inputs {
    std::vector<Table> tables;
    std::vector<sysid::IdentificationData> data;
    std::optional<Table> val;
  };

  struct Training {
    sysid::IdentifiedModel model;
    double elapsed_s = 0;
  };

  // The free run and the one-step prediction on the validation table.
  struct Validation {
    std::optional<sysid::ModelResponse> sim;
    std::optional<sysid::ModelResponse> pred;
  };

  void run() const {
    // Everything that can be checked without the data, before reading any of it.
    sysid::IdentificationOptions o = identification_options();
    o.validate();
    const ColumnNames names = check_settings(o);
    OutputFiles destinations;
    for (const std::filesystem::path& path : train) destinations.add_input(path);
    if (validate) destinations.add_input(*validate);
    destinations.add_output(json_path, "--json");
    destinations.add_output(sim_path, "-o");
    destinations.check();

    const Inputs read = read_inputs(names);
    warn_rates(read.tables, read.val);
    const Training training = train_model(read.data, o);
    const sysid::IdentifiedModel& model = training.model;

    nlohmann::json out = sysid::to_json(model);
    nlohmann::json files = nlohmann::json::array();
    for (const Table& t : read.tables) {
      files.push_back({{"file", t.file}, {"rows", {t.from, t.to}}});
    }
    out["training"]["files"] = files;

    print_model(model, o, read.tables.size(), training.elapsed_s);
    const Validation validation = validate_model(model, read.val, names, out);
    write_outputs(destinations, out, read.val, validation, names);
  }

  sysid::IdentificationOptions identification_options() const {
    sysid::IdentificationOptions o;
    o.orders.na = na;
    o.orders.nb = nb;
    o.orders.nk = nk;
    o.basis = parse_enum<sysid::BasisKind>(basis);
    o.basis_functions = functions;
    o.latent_lags = latent_lags;
    o.domain_scale = domain_scale;
    o.lava.sweeps = sweeps;
    return o;
  }

  // The column names and the settings that depend on each other.
  ColumnNames check_settings(const sysid::IdentificationOptions& o) const {
    const std::vector<std::string> input_names = column_names(inputs);
    const std::vector<std::string> output_names = column_names(outputs);
    if (output_names.empty()) {
      throw ConfigError("--output names no column. Fix: e.g. --output y");
    }
    if (input_names.empty()) throw ConfigError("--input names no column. Fix: e.g. --input u");
    require_distinct_columns(input_names, output_names);
    if (sim_path && !validate) {
      throw ConfigError(
          "-o writes the simulated validation data, but no --validate file was "
          "given. Fix: add --validate V.csv or leave out -o");
    }
    if (validate && init < o.orders.max_lag()) {
      throw ConfigError("--init " + std::to_string(init) + " is shorter than the " +
                        std::to_string(o.orders.max_lag()) +
                        " samples of history the orders need. Fix: use --init " +
                        std::to_string(std::max<Index>(o.orders.max_lag(), 50)));
    }
    return {input_names, output_names};
  }

  Inputs read_inputs(const ColumnNames& names) const {
    const std::vector<std::string>& input_names = names.inputs;
    const std::vector<std::string>& output_names = names.outputs;
    const RowRange train_range = parse_rows(train_rows, "--train-rows");
    const RowRange validate_range = parse_rows(validate_rows, "--validate-rows");

    Inputs result;
    std::vector<Table>& tables = result.tables;
    std::vector<sysid::IdentificationData>& data = result.data;
    for (const std::filesystem::path& path : train) {
      Table t = read_table(path, rate_hz, train_range, "--train-rows");
      t.input = columns(t, input_names, "input", kNameFix);
      t.output = columns(t, output_names, "output", kNameFix);
      data.push_back({t.input, t.output, t.file, t.line(0), input_names, output_names});
      tables.push_back(std::move(t));
    }
    std::optional<Table>& val = result.val;
    if (validate) {
      val = read_table(*validate, rate_hz, validate_range, "--validate-rows");
      val->input = columns(*val, input_names, "input", kNameFix);
      val->output = columns(*val, output_names, "output", kNameFix);
      if (val->rows() <= init) {
        throw InputError("the validation data have " + std::to_string(val->rows()) +
                             " rows, not more than the " + std::to_string(init) +
                             " that initialise the simulation",
                         Location{val->file, {}, {}, {}, {}},
                         "use a longer validation record or a smaller --init");
      }
    }
    return result;
  }

  // The identification, with its progress on a terminal and its warnings.
  static Training train_model(const std::vector<sysid::IdentificationData>& data,
                              sysid::IdentificationOptions o) {
    if (isatty(STDERR_FILENO)) {
      o.progress = [](Index done, Index total) {
        std::cerr << "\rtraining: " << done << "/" << total << " samples" << std::flush;
      };
    }
    const auto start = std::chrono::steady_clock::now();
    Training result{sysid::identify(data, o), 0.0};
    result.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.progress) std::cerr << "\n";
    for (const std::string& warning : result.model.warnings)
      std::cerr << "mova: warning: " << warning << "\n";
    return result;
  }

  void print_model(const sysid::IdentifiedModel& model, const sysid::IdentificationOptions& o,
                   std::size_t files, double elapsed_s) const {
    const Index n_phi = model.theta.cols();
    std::cout << "identified " << (o.basis == sysid::BasisKind::kNone ? "an ARX" : "a LAVA")
              << " model from " << files << (files == 1 ? " file" : " files") << ": "
              << model.training_samples << " training samples in " << fixed(elapsed_s, 2) << " s\n"
              << "  orders na " << na << ", nb " << nb << ", nk " << nk;
    if (o.basis != sysid::BasisKind::kNone) {
      std::cout << "; " << enum_name(o.basis) << " basis, M " << functions << ", latent lags "
                << latent_lags << " (" << model.basis.dimension() << " latent variables)";
    }
    std::cout
        << "\n  n_phi " << n_phi << ", n_gamma " << model.basis.size() << ", nz " << model.nz()
        << ", ||Z||_0 " << model.nonzero() << " of " << model.nz()
        << "; condition of sum phi phi^T (scaled) "
        << (std::isinf(model.phi_gram_condition)
                ? std::string("> 1e16 (numerically singular)")
                : (std::ostringstream() << std::setprecision(3) << model.phi_gram_condition).str())
        << "\n";
  }

  // The free run (7.6)–(7.9) and the one-step prediction on the validation table, printed and
  // added to `out` as "validation".
  Validation validate_model(const sysid::IdentifiedModel& model, const std::optional<Table>& val,
                            const ColumnNames& names, nlohmann::json& out) const {
    const std::vector<std::string>& output_names = names.outputs;
    Validation result;
    std::optional<sysid::ModelResponse>& sim = result.sim;
    std::optional<sysid::ModelResponse>& pred = result.pred;
    if (!val) {
      std::cout << "  no validation (--validate not given): the model is not checked on "
                   "other data\n";
    } else {
      sim = sysid::simulate(model, val->input, val->output, init);
      pred = sysid::predict(model, val->input, val->output, init);
      const Index simulated = val->rows() - init;
      const sysid::FitMetrics one_step = response_metrics(val->output, *pred);
      nlohmann::json v = sysid::validation_to_json(*sim, *pred, val->output);
      v["file"] = val->file;
      v["rows"] = {val->from, val->to};
      std::cout << "  validation on " << val->file << ": " << val->rows() << " samples, the first "
                << init << " initialise the simulation\n";
      if (sim->diverged_at >= 0) {
        print_metrics(output_names, nullptr, &one_step);
      } else {
        const sysid::FitMetrics free_run = response_metrics(val->output, *sim);
        print_metrics(output_names, &free_run, &one_step);
      }
      if (model.basis.size() > 0) {
        std::cout << "  free run: " << sim->clamped << " of " << simulated
                  << " samples had a latent variable clamped to the basis domain\n";
      }
      out["validation"] = v;
      warn_clamped(*sim, simulated);
    }
    return result;
  }

  // The model file, and the simulated validation rows unless the free run diverged.
  void write_outputs(OutputFiles& destinations, const nlohmann::json& out,
                     const std::optional<Table>& val, const Validation& validation,
                     const ColumnNames& names) const {
    const std::vector<std::string>& output_names = names.outputs;
    const std::optional<sysid::ModelResponse>& sim = validation.sim;
    const std::optional<sysid::ModelResponse>& pred = validation.pred;
    const std::string cause =
        "the training data do not determine the model (too little excitation for these orders "
        "and basis: --na, --nb, --M)";
    destinations.stage_json(json_path, out, cause);
    if (sim && sim->diverged_at >= 0) {
      // The model is kept for inspection; the diverged simulation is not written.
      destinations.commit();
      std::cout << "wrote " << json_path->string() << "\n";
      throw CommandFailure(divergence_message(
          *val, *sim,
          "; " + json_path->string() + " has the model, with null free-run metrics" +
              (sim_path ? std::string(", and ") + sim_path->string() + " was not written"
                        : std::string())));
    }
    if (sim_path)
      stage_responses(destinations, *sim_path, *val, output_names, sim->output, &pred->output);
    destinations.commit();
    std::cout << "wrote " << json_path->string() << "\n";
    if (sim_path) {
      std::cout << "wrote " << sim_path->string() << ": the validation rows with the columns "
                << joined(output_names) << " simulated (_sim) and predicted one step (_pred)\n";
    }
  }

  // The model works on samples: training and validation must share a sample rate. Said only
  // when the files have time stamps.
  static void warn_rates(const std::vector<Table>& tables, const std::optional<Table>& val) {
    std::vector<const Table*> timed;
    for (const Table& t : tables) {
      if (t.has_time) timed.push_back(&t);
    }
    if (val && val->has_time) timed.push_back(&*val);
    if (timed.empty()) return;
    for (const Table* t : timed) {
      std::cout << "  " << t->file << ": time stamps at " << fixed(t->rec.nominal_rate_hz, 3)
                << " Hz (the model works on samples; the time stamps are not used)\n";
    }
    const auto [lo, hi] =
        std::minmax_element(timed.begin(), timed.end(), [](const Table* a, const Table* b) {
          return a->rec.nominal_rate_hz < b->rec.nominal_rate_hz;
        });
    if ((*hi)->rec.nominal_rate_hz > 1.01 * (*lo)->rec.nominal_rate_hz) {
      std::cerr << "mova: warning: the files have different sample rates ("
                << (*lo)->rec.nominal_rate_hz << " Hz in " << (*lo)->file << ", "
                << (*hi)->rec.nominal_rate_hz << " Hz in " << (*hi)->file
                << "): a model of samples only holds at the rate it was identified at; resample "
                   "them to one rate (mova resample)\n";
    }
  }
};

// ---------------------------------------------------------------------------------------------

// The model file as JSON; errors name the file (and the line of a syntax error).
nlohmann::json read_model_json(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError("cannot read the model file", Location{path.string(), {}, {}, {}, {}},
                     "give the JSON file written by mova identify --json");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    Location where{path.string(), {}, {}, {}, {}};
    const auto end = std::min(text.size(), static_cast<std::size_t>(e.byte));
    where.line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n');
    throw InputError("the model file is not valid JSON", where,
                     "give the JSON file written by mova identify --json (a cut-off or "
                     "hand-edited file does not load)");
  }
}

struct SimulateModelCommand {
  std::filesystem::path model_path;
  std::filesystem::path data_path;
  std::optional<std::filesystem::path> output;
  std::optional<std::filesystem::path> json_path;
  Index init = 50;
  std::string rows;
  double rate_hz = 0;

  void run() const {
    if (!output) {
      throw ConfigError("mova simulate-model needs -o OUT.csv. Fix: add -o simulated.csv");
    }
    OutputFiles destinations;
    destinations.add_input(model_path);
    destinations.add_input(data_path);
    destinations.add_output(output, "-o");
    destinations.add_output(json_path, "--json");
    destinations.check();
    const RowRange range = parse_rows(rows, "--rows");
    const nlohmann::json j = read_model_json(model_path);
    sysid::IdentifiedModel model;
    try {
      model = sysid::model_from_json(j);
    } catch (const ConfigError& e) {
      throw ConfigError(model_path.string() + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {  // a field of the wrong type
      throw ConfigError(model_path.string() + ": the model file has a field of the wrong type (" +
                        e.what() + "). Fix: use a model written by mova identify");
    }
    if (static_cast<Index>(model.input_names.size()) != model.inputs ||
        static_cast<Index>(model.output_names.size()) != model.outputs) {
      throw ConfigError(model_path.string() + ": the model's config names " +
                        std::to_string(model.input_names.size()) + " inputs and " +
                        std::to_string(model.output_names.size()) + " outputs (\"inputs\", " +
                        "\"outputs\") but has " + std::to_string(model.inputs) + " and " +
                        std::to_string(model.outputs) +
                        ". Fix: use a model written by mova identify");
    }
    if (init < model.max_lag()) {
      throw ConfigError("--init " + std::to_string(init) + " is shorter than the " +
                        std::to_string(model.max_lag()) +
                        " samples of history the model's orders need. Fix: use --init " +
                        std::to_string(std::max<Index>(model.max_lag(), 50)));
    }
    Table t = read_table(data_path, rate_hz, range, "--rows");
    const std::string fix =
        "give a file with the columns the model was identified with "
        "(inputs " +
        joined(model.input_names) + "; outputs " + joined(model.output_names) +
        "), e.g. by renaming its header";
    t.input = columns(t, model.input_names, "input", fix);
    t.output = columns(t, model.output_names, "output", fix);
    if (t.rows() <= init) {
      throw InputError("the data have " + std::to_string(t.rows()) + " rows, not more than the " +
                           std::to_string(init) + " that initialise the simulation",
                       Location{t.file, {}, {}, {}, {}}, "use a longer record or a smaller --init");
    }
    const sysid::ModelResponse sim = sysid::simulate(model, t.input, t.output, init);
    const Index simulated = t.rows() - init;
    nlohmann::json out = sysid::to_json(sim, t.output);
    out["model"] = model_path.string();
    out["file"] = t.file;
    out["rows"] = {t.from, t.to};
    std::cout << "simulated " << model_path.string() << " on " << t.file << ": " << t.rows()
              << " samples, the first " << init << " initialise the simulation\n";
    if (sim.diverged_at >= 0) {
      destinations.stage_json(json_path, out, "the model is unstable on these data");
      destinations.commit();
      throw CommandFailure(divergence_message(
          t, sim,
          std::string("; ") + output->string() + " was not written" +
              (json_path ? ", " + json_path->string() + " has null metrics" : std::string())));
    }
    const sysid::FitMetrics fit = response_metrics(t.output, sim);
    print_metrics(model.output_names, &fit, nullptr);
    if (model.basis.size() > 0) {
      std::cout << "  " << sim.clamped << " of " << simulated
                << " samples had a latent variable clamped to the basis domain\n";
    }
    warn_clamped(sim, simulated);
    stage_responses(destinations, *output, t, model.output_names, sim.output, nullptr);
    destinations.stage_json(json_path, out, "the model is unstable on these data");
    destinations.commit();
    std::cout << "wrote " << output->string() << ": the rows with " << joined(model.output_names)
              << " simulated (_sim)\n";
  }
};

}  // namespace

void add_identify_command(CLI::App& app) {
  auto command = std::make_shared<IdentifyCommand>();
  CLI::App* sub = app.add_subcommand(
      "identify",
      "Identify an ARX or LAVA model y(t) = Theta phi(t) + Z gamma(t) (Paper III (7.2)-(7.5)) "
      "from tables of inputs and outputs, and validate it by free-run simulation (7.6)-(7.9)");
  sub->footer(
      "phi(t) = [y(t-1) ... y(t-na), u(t-nk) ... u(t-nk-nb+1), 1] (7.3). The latent basis gamma "
      "is a\nfunction of the outputs y(t-1) ... y(t-min(L, na)) and the inputs u(t-nk) ... "
      "u(t-nk-min(L, nb)+1),\nL = --latent-lags: the lags are capped by na and nb, so that "
      "Paper III's counts follow\n(balance (na, nb) = (0, 6), L = 1: the 4 current states, "
      "n_gamma = M^4; servo (1, 2), L = 2:\ny(t-1) and two lags of 2 inputs, M^5). n_gamma = "
      "M^D for D latent variables.\nFiles without a time column are read row by row (no --rate "
      "needed).\n");
  sub->add_option("--train", command->train,
                  "training table(s) (.csv), comma separated; statistics carry over from one to "
                  "the next, the regressor history does not")
      ->required()
      ->delimiter(',');
  sub->add_option("--validate", command->validate,
                  "validation table (.csv): free-run simulation and one-step prediction");
  sub->add_option("--input", command->inputs, "input columns u, comma separated")->required();
  sub->add_option("--output", command->outputs, "output columns y, comma separated")->required();
  sub->add_option("--na", command->na, "past outputs in phi")
      ->required()
      ->check(non_negative_number());
  sub->add_option("--nb", command->nb, "input lags in phi")
      ->required()
      ->check(non_negative_number());
  sub->add_option("--nk", command->nk, "delay of the first input lag")
      ->check(non_negative_number());
  sub->add_option("--latent-lags", command->latent_lags,
                  "lags of outputs and inputs in gamma, capped by na and nb (see below)")
      ->check(positive_number());
  sub->add_option("--M", command->functions, "basis functions per latent variable")
      ->check(positive_number());
  sub->add_option("--basis", command->basis, "laplace, fourier or none (none: the ARX model)");
  sub->add_option("--init", command->init,
                  "validation samples that initialise the free run (measured outputs), left "
                  "out of the metrics; >= the orders' history")
      ->check(non_negative_number());
  sub->add_option("--domain-scale", command->domain_scale,
                  "half-width of the basis domain per latent variable, times its largest "
                  "deviation from the mean in the training data (>= 1; 1.2-1.5)");
  sub->add_option("--sweeps", command->sweeps, "coordinate-descent passes over Z per sample")
      ->check(positive_number());
  sub->add_option("--train-rows", command->train_rows,
                  "FROM:TO, 0-based data rows [FROM, TO) of every training file (Silverbox: "
                  "40650:105712)");
  sub->add_option("--validate-rows", command->validate_rows,
                  "FROM:TO, 0-based data rows [FROM, TO) of the validation file (Silverbox: "
                  "105712:127400)");
  sub->add_option("--rate", command->rate_hz,
                  "[Hz] sample rate of files without a time column (only for the -o file's t_s; "
                  "default: the row number)")
      ->check(positive_number());
  sub->add_option("--json", command->json_path, "the model and its validation (.json)")->required();
  sub->add_option("-o,--simulated", command->sim_path,
                  "the validation rows plus <output>_sim (free run) and <output>_pred (one "
                  "step) columns (.csv)");
  sub->callback([command] { command->run(); });

  auto sim = std::make_shared<SimulateModelCommand>();
  CLI::App* s = app.add_subcommand(
      "simulate-model",
      "Free-run simulation (7.6)-(7.7) of a model written by mova identify on new data, with "
      "RMSE and FIT (7.8)-(7.9)");
  s->add_option("MODEL", sim->model_path, "the model (.json from mova identify --json)")
      ->required();
  s->add_option("REC", sim->data_path,
                "table (.csv) with the model's input and output columns (the config's \"inputs\" "
                "and \"outputs\")")
      ->required();
  s->add_option("-o,--output", sim->output, "the rows plus <output>_sim columns (.csv)");
  s->add_option("--json", sim->json_path, "a summary: rmse, fit per output, clamped");
  s->add_option("--init", sim->init,
                "samples that initialise the free run (measured outputs), left out of the "
                "metrics")
      ->check(non_negative_number());
  s->add_option("--rows", sim->rows, "FROM:TO, 0-based data rows [FROM, TO) to use");
  s->add_option("--rate", sim->rate_hz,
                "[Hz] sample rate of a file without a time column (only for the -o file's t_s)")
      ->check(positive_number());
  s->callback([sim] { sim->run(); });
}

}  // namespace mova::cli
