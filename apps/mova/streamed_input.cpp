#include "streamed_input.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "mova/core/error.hpp"

#include "mova/io/timing.hpp"

namespace mova::cli {

namespace {

// The sensor matrices of a recording with their names ("acc", "gyr2", ...), as
// io::drop_incomplete_samples names them.
std::vector<std::pair<std::string, const Samples3*>> sensors_of(const Recording& rec) {
  std::vector<std::pair<std::string, const Samples3*>> out;
  const bool numbered = rec.imus.size() > 1;
  for (std::size_t i = 0; i < rec.imus.size(); ++i) {
    const ImuSamples& imu = rec.imus[i];
    const std::string n = numbered ? std::to_string(i + 1) : "";
    for (const auto& [word, m] :
         {std::pair{"acc", &imu.acc}, std::pair{"gyr", &imu.gyr}, std::pair{"mag", &imu.mag}}) {
      if (m->rows() > 0) out.emplace_back(std::string(word) + n, m);
    }
  }
  return out;
}

}  // namespace

Eigen::Index CompleteBlocks::default_block_samples() {
  const char* text = std::getenv("MOVA_BLOCK_SAMPLES");
  if (text == nullptr) return kBlockSamples;
  char* end = nullptr;
  const long long value = std::strtoll(text, &end, 10);
  if (end == text || *end != '\0' || value <= 0) {
    throw ConfigError(std::string("the environment variable MOVA_BLOCK_SAMPLES must be a positive "
                                  "integer, got '") +
                      text + "'. Fix: unset it (it is meant for tests)");
  }
  return static_cast<Eigen::Index>(value);
}

CompleteBlocks::CompleteBlocks(const io::ReadOptions& options, const std::filesystem::path& path,
                               Eigen::Index block_samples)
    : stream_(path, options, block_samples) {
  Recording raw;
  stream_.next(raw);
  for (const auto& [name, samples] : sensors_of(raw)) {
    Missing m;
    m.name = name;
    missing_.push_back(m);
  }
  first_ = drop_incomplete(raw);
  header_ = io::slice_samples(first_, 0, std::min<Eigen::Index>(1, first_.size()));
  Recording second;
  if (stream_.next(second)) {
    second_ = drop_incomplete(second);
  } else {
    first_is_whole_ = true;
  }
}

bool CompleteBlocks::next(Recording& block) {
  bool more = true;
  if (state_ == State::kFirst) {
    block = std::move(first_);
    state_ = State::kSecond;
  } else if (state_ == State::kSecond && second_) {
    block = std::move(*second_);
    second_.reset();
    state_ = State::kStream;
  } else if (state_ == State::kStream) {
    Recording raw;
    more = stream_.next(raw);
    if (more) block = drop_incomplete(raw);
  } else {
    more = false;
  }
  if (!more) {
    block = Recording{};
    for (Missing& m : missing_) close_span(m);
    state_ = State::kEnded;
    return false;
  }
  kept_ += block.size();
  return true;
}

void CompleteBlocks::close_span(Missing& m) const {
  if (!m.open) return;
  m.open = false;
  if (++m.spans <= 3) {
    char span[64];
    std::snprintf(span, sizeof span, "%s%.3f–%.3f s", m.listed.empty() ? "" : ", ", m.open_begin_s,
                  m.last_missing_s);
    m.listed += span;
  }
}

Recording CompleteBlocks::drop_incomplete(const Recording& block) {
  const auto sensors = sensors_of(block);
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<std::size_t>(block.size()));
  for (Eigen::Index k = 0; k < block.size(); ++k) {
    bool complete = true;
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      Missing& m = missing_[s];
      if (sensors[s].second->row(k).allFinite()) {
        close_span(m);
        continue;
      }
      complete = false;
      ++m.count;
      if (!m.open) {
        m.open = true;
        m.open_begin_s = block.t_s(k);
      }
      m.last_missing_s = block.t_s(k);
    }
    if (complete) kept.push_back(k);
  }
  read_ += block.size();
  if (static_cast<Eigen::Index>(kept.size()) == block.size()) return block;
  Recording out = block;
  const auto n = static_cast<Eigen::Index>(kept.size());
  auto take = [&](const auto& from, auto& to) {
    if (from.rows() == 0) return;
    to.resize(n, from.cols());
    for (Eigen::Index j = 0; j < n; ++j) to.row(j) = from.row(kept[static_cast<std::size_t>(j)]);
  };
  Eigen::MatrixXd t;
  take(Eigen::MatrixXd(block.t_s), t);
  out.t_s = t.col(0);
  for (std::size_t i = 0; i < block.imus.size(); ++i) {
    take(block.imus[i].acc, out.imus[i].acc);
    take(block.imus[i].gyr, out.imus[i].gyr);
    take(block.imus[i].mag, out.imus[i].mag);
  }
  for (std::size_t c = 0; c < block.extra.size(); ++c) {
    Eigen::MatrixXd column;
    take(Eigen::MatrixXd(block.extra[c].values), column);
    out.extra[c].values = column.col(0);
  }
  return out;
}

std::vector<std::string> CompleteBlocks::notes() const {
  std::vector<std::string> notes = stream_.notes();
  // As io::drop_incomplete_samples notes them: per sensor, when any sample was left out.
  for (const Missing& m : missing_) {
    if (m.count == 0) continue;
    Missing closed = m;
    close_span(closed);
    std::string spans = closed.listed;
    if (closed.spans > 3) spans += " and " + std::to_string(closed.spans - 3) + " more";
    notes.push_back(std::to_string(m.count) + " samples left out where " + m.name +
                    " has a gap of its own: " + spans);
  }
  return notes;
}

void append_samples(Recording& to, const Recording& block) {
  const Eigen::Index n = to.size();
  const Eigen::Index m = block.size();
  to.t_s.conservativeResize(n + m);
  to.t_s.tail(m) = block.t_s;
  for (std::size_t i = 0; i < to.imus.size(); ++i) {
    for (const auto& [into, from] : {std::pair{&to.imus[i].acc, &block.imus[i].acc},
                                     std::pair{&to.imus[i].gyr, &block.imus[i].gyr},
                                     std::pair{&to.imus[i].mag, &block.imus[i].mag}}) {
      if (into->rows() == 0 && from->rows() == 0) continue;
      into->conservativeResize(n + m, 3);
      into->bottomRows(m) = *from;
    }
  }
  for (std::size_t c = 0; c < to.extra.size(); ++c) {
    to.extra[c].values.conservativeResize(n + m);
    to.extra[c].values.tail(m) = block.extra[c].values;
  }
}

void add_to_prefix(Recording& prefix, const Recording& block) {
  const Eigen::Index room = kPlausibilitySamples - prefix.size();
  if (room <= 0) return;
  if (block.size() <= room) {
    append_samples(prefix, block);
  } else {
    append_samples(prefix, io::slice_samples(block, 0, room));
  }
}

std::string prefix_note(const Recording& prefix) {
  char note[200];
  std::snprintf(note, sizeof note,
                "the plausibility checks (units, gravity, gyroscope bias) looked at the first "
                "%ld samples, %.3f–%.3f s",
                static_cast<long>(prefix.size()), prefix.size() > 0 ? prefix.t_s(0) : 0.0,
                prefix.size() > 0 ? prefix.t_s(prefix.size() - 1) : 0.0);
  return note;
}

}  // namespace mova::cli
