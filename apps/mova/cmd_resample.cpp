// mova resample REC -o OUT.csv: a copy of a recording on a regular time grid.

#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/io/timing.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

struct ResampleCommand {
  InputOptions input;
  std::filesystem::path output;

  void run() {
    input.resample = true;
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(output, "-o");
    outputs.check();
    const Recording rec = input.read();
    outputs.stage_recording(output, rec,
                            "the rate (--rate) is too high or too low for the time stamps");
    outputs.commit();
    std::cout << "wrote " << output.string() << ": " << rec.size() << " samples at "
              << fixed(rec.nominal_rate_hz, 3) << " Hz (" << fixed(rec.duration_s(), 3) << " s)\n";
    print_notes(rec);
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
