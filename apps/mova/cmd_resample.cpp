// mova resample REC -o OUT.csv: a copy of a recording on a regular time grid.
//
// Streamed: the reader resamples block by block and each block is appended to the output's
// temporary, so the memory does not grow with the recording's length.

#include <algorithm>
#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/recording_stream.hpp"
#include "mova/io/timing.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

// Samples per block read and written: a few MB of a 100 Hz recording.
constexpr Eigen::Index kBlockSamples = Eigen::Index{1} << 16;

struct ResampleCommand {
  InputOptions input;
  std::filesystem::path output;

  void run() {
    input.resample = true;
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(output, "-o");
    outputs.check();
    io::RecordingStream stream(input.path, input.read_options(), kBlockSamples);
    const std::string cause = "the rate (--rate) is too high or too low for the time stamps";
    OutputFiles::StreamedRecording* out = nullptr;
    Recording block;
    Recording first;  // the first sample's time, rate and provenance, for the report
    double t_last = 0.0;
    std::vector<std::string> notes;
    while (stream.next(block)) {
      // As InputOptions::read: samples in which a sensor is missing are left out.
      block = io::drop_incomplete_samples(block);
      for (const std::string& note : block.provenance.notes) {
        if (std::find(notes.begin(), notes.end(), note) == notes.end()) notes.push_back(note);
      }
      if (block.size() == 0) continue;
      if (out == nullptr) {
        out = &outputs.stream_recording(output, block, cause);
        first = io::slice_samples(block, 0, 1);
      }
      out->write(block);
      t_last = block.t_s(block.size() - 1);
    }
    if (out == nullptr) {
      throw InputError("the recording has no complete sample to resample",
                       Location{input.path.string(), {}, {}, {}, {}},
                       "check the file and the --from/--to range");
    }
    outputs.commit();
    for (const std::string& note : stream.notes()) {
      if (std::find(notes.begin(), notes.end(), note) == notes.end()) notes.push_back(note);
    }
    first.provenance.notes = notes;
    std::cout << "wrote " << output.string() << ": " << out->samples() << " samples at "
              << fixed(first.nominal_rate_hz, 3) << " Hz (" << fixed(t_last - first.t_s(0), 3)
              << " s)\n";
    print_notes(first);
  }
};

}  // namespace

void add_resample_command(CLI::App& app) {
  auto command = std::make_shared<ResampleCommand>();
  CLI::App* sub = app.add_subcommand(
      "resample",
      "Interpolate a recording linearly onto a regular grid t0 + k/fs (fs = --rate or the "
      "median rate rounded to 1 Hz) and write it as CSV");
  command->input.add_to(sub, /*with_allow_gaps_flag=*/true, /*with_resample_flag=*/false);
  sub->add_option("-o,--output", command->output, "the resampled recording to write (.csv)")
      ->required();
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
