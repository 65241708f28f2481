// mova split REC -o DIR [--at-gaps] [--every S]: one CSV file per contiguous piece of a
// recording, so that each can be analysed on its own.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "mova/io/writer.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

namespace fs = std::filesystem;

// "walk.csv.gz" -> "walk", an export folder "walk/" -> "walk".
std::string stem_of(const fs::path& input) {
  fs::path name = input.filename().empty() ? input.parent_path().filename() : input.filename();
  std::string stem = name.string();
  for (const std::string suffix : {".gz", ".csv", ".txt"}) {
    if (stem.size() > suffix.size() && stem.ends_with(suffix))
      stem.resize(stem.size() - suffix.size());
  }
  return stem.empty() ? std::string("recording") : stem;
}

struct SplitCommand {
  InputOptions input;
  fs::path output_dir;
  io::SplitOptions options;

  void run() {
    options.validate();
    if (!options.at_gaps && options.every_s == 0.0) {
      throw ConfigError("nothing to split by. Fix: give --at-gaps, --every SECONDS, or both");
    }
    std::error_code ec;
    if (fs::exists(output_dir, ec) && !fs::is_directory(output_dir, ec)) {
      throw ConfigError("-o " + output_dir.string() +
                        " exists and is not a folder. Fix: give a folder for the pieces");
    }
    if (fs::exists(output_dir, ec) && fs::equivalent(output_dir, input.path, ec)) {
      throw ConfigError("-o " + output_dir.string() +
                        " is the recording's own folder. Fix: write the pieces to another folder");
    }
    // Pieces of an earlier split would mix with this one's (part004 of a run of 11 beside the 3
    // of this run): refused, not overwritten piece by piece.
    const std::string stem = stem_of(input.path);
    std::vector<std::string> earlier;
    for (const auto& entry : fs::directory_iterator(output_dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(stem + "_part", 0) == 0 && entry.path().extension() == ".csv") {
        earlier.push_back(name);
      }
    }
    if (!earlier.empty()) {
      std::sort(earlier.begin(), earlier.end());
      throw ConfigError("-o " + output_dir.string() + " already holds " +
                        std::to_string(earlier.size()) + " piece(s) of an earlier split (" +
                        earlier.front() + (earlier.size() > 1 ? ", …" : "") +
                        "). Fix: remove them, or give another folder");
    }
    // Read leniently: the gaps are what --at-gaps cuts at; split() refuses them otherwise.
    InputOptions lenient = input;
    lenient.allow_gaps = true;
    const Recording rec = io::read_recording(lenient.path, lenient.read_options());
    const std::vector<Recording> pieces = io::split(rec, options);

    // All pieces are written into a temporary folder first and moved into place only when every
    // one is complete: a failure leaves none of them behind.
    fs::create_directories(output_dir, ec);
    if (ec) {
      throw ConfigError("cannot create the folder " + output_dir.string() + ": " + ec.message() +
                        ". Fix: give a folder that can be written");
    }
    const fs::path staging = output_dir / (".mova-split-" + std::to_string(::getpid()));
    fs::create_directory(staging, ec);
    if (ec) {
      throw ConfigError("cannot write into " + output_dir.string() + ": " + ec.message() +
                        ". Fix: give a folder that can be written");
    }
    std::vector<fs::path> names;
    try {
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "_part%03zu.csv", i + 1);
        names.emplace_back(stem + name);
        io::write_recording_csv(staging / names.back(), pieces[i]);
      }
      for (const fs::path& name : names) fs::rename(staging / name, output_dir / name);
    } catch (...) {
      fs::remove_all(staging, ec);
      throw;
    }
    fs::remove_all(staging, ec);

    std::cout << rec.provenance.source << ": " << pieces.size() << " piece(s) written to "
              << output_dir.string() << "\n";
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const Recording& p = pieces[i];
      std::cout << "  " << names[i].string() << ": " << fixed(p.t_s(0), 3) << "–"
                << fixed(p.t_s(p.size() - 1), 3) << " s, " << p.size() << " samples\n";
    }
    print_notes(pieces.front());
  }
};

}  // namespace

void add_split_command(CLI::App& app) {
  auto command = std::make_shared<SplitCommand>();
  CLI::App* sub = app.add_subcommand(
      "split",
      "One CSV file per contiguous piece of a recording: cut at the gaps of any sensor "
      "and/or every S seconds");
  command->input.add_to(sub, /*with_allow_gaps_flag=*/false, /*with_resample_flag=*/false);
  sub->add_option("-o,--output", command->output_dir,
                  "folder for the pieces, REC's name + _part001.csv, _part002.csv, ...")
      ->required();
  command->options.at_gaps = false;
  sub->add_flag("--at-gaps", command->options.at_gaps,
                "cut at every gap of any sensor (samples inside a sensor's gap are left out)");
  sub->add_option("--every", command->options.every_s, "[s] cut into pieces of this duration")
      ->check(non_negative_number());
  sub->add_option("--min-samples", command->options.min_samples,
                  "pieces with fewer samples are left out (default 2)")
      ->check(CLI::Range(2, 1 << 30));
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
