#include "mova/io/recording_stream.hpp"

#include <algorithm>

#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"

namespace mova::io {

// First implementation: the whole recording is read, then handed out in blocks. The block
// contract is what consumers rely on; the streaming CSV reader replaces this body.
struct RecordingStream::Impl {
  Recording whole;
  Eigen::Index block_samples = 0;
  Eigen::Index next = 0;
};

RecordingStream::RecordingStream(const std::filesystem::path& path, const ReadOptions& options,
                                 Eigen::Index block_samples)
    : impl_(std::make_unique<Impl>()) {
  if (block_samples <= 0) throw ConfigError("RecordingStream: block_samples must be > 0");
  impl_->whole = read_recording(path, options);
  impl_->block_samples = block_samples;
}

RecordingStream::~RecordingStream() = default;
RecordingStream::RecordingStream(RecordingStream&&) noexcept = default;
RecordingStream& RecordingStream::operator=(RecordingStream&&) noexcept = default;

bool RecordingStream::next(Recording& block) {
  const Eigen::Index n = impl_->whole.size();
  if (impl_->next >= n) {
    block = Recording{};
    return false;
  }
  const Eigen::Index end = std::min(n, impl_->next + impl_->block_samples);
  block = slice_samples(impl_->whole, impl_->next, end);
  impl_->next = end;
  return true;
}

Eigen::Index RecordingStream::samples_read() const { return impl_->next; }

const std::vector<std::string>& RecordingStream::notes() const {
  return impl_->whole.provenance.notes;
}

}  // namespace mova::io
