#include "mova/io/recording_stream.hpp"

#include <algorithm>
#include <optional>

#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "text_table.hpp"

namespace mova::io {

namespace {

// A file that read_recording reads with the CSV reader (not an export folder).
bool is_csv_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const std::string name = detail::to_lower(path.filename().string());
  for (const std::string_view suffix : {".csv", ".csv.gz", ".txt", ".txt.gz"}) {
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return true;
    }
  }
  return false;
}

}  // namespace

// A CSV file is read chunk by chunk (detail::CsvStream); what cannot stream (export folders,
// whose sensor files are merged onto one time base, and multi-rate CSV files) is read whole
// and handed out in blocks.
struct RecordingStream::Impl {
  std::unique_ptr<detail::CsvStream> csv;
  Recording part;  // the samples read and not yet handed out start at `next`
  Eigen::Index part_next = 0;
  bool whole = false;
  std::vector<std::string> whole_notes;
  Eigen::Index block_samples = 0;
  Eigen::Index handed_out = 0;
};

RecordingStream::RecordingStream(const std::filesystem::path& path, const ReadOptions& options,
                                 Eigen::Index block_samples, std::size_t chunk_bytes)
    : impl_(std::make_unique<Impl>()) {
  if (block_samples <= 0) throw ConfigError("RecordingStream: block_samples must be > 0");
  if (chunk_bytes == 0) throw ConfigError("RecordingStream: chunk_bytes must be > 0");
  options.validate();
  impl_->block_samples = block_samples;
  if (is_csv_file(path)) impl_->csv = detail::CsvStream::open(path, options, chunk_bytes);
  if (!impl_->csv) {
    impl_->part = read_recording(path, options);
    impl_->whole_notes = impl_->part.provenance.notes;
    impl_->whole = true;
  }
}

RecordingStream::~RecordingStream() = default;
RecordingStream::RecordingStream(RecordingStream&&) noexcept = default;
RecordingStream& RecordingStream::operator=(RecordingStream&&) noexcept = default;

bool RecordingStream::next(Recording& block) {
  Impl& s = *impl_;
  while (s.part_next >= s.part.size()) {
    if (s.whole || !s.csv->next(s.part)) {
      s.part = Recording{};
      s.part_next = 0;
      block = Recording{};
      return false;
    }
    s.part_next = 0;
  }
  const Eigen::Index end = std::min(s.part.size(), s.part_next + s.block_samples);
  if (s.part_next == 0 && end == s.part.size()) {
    block = std::move(s.part);
    s.part = Recording{};
  } else {
    block = slice_samples(s.part, s.part_next, end);
  }
  s.handed_out += end - s.part_next;
  s.part_next = end;
  return true;
}

Eigen::Index RecordingStream::samples_read() const { return impl_->handed_out; }

const std::vector<std::string>& RecordingStream::notes() const {
  return impl_->csv ? impl_->csv->notes() : impl_->whole_notes;
}

}  // namespace mova::io
