// A small driver for bench/read_speed.py and the memory measurement of reading: reads a
// recording with io::RecordingStream block by block (default) or whole with read_recording
// (--whole), and prints the samples, the duration and a checksum of the samples, so that the two
// can be compared and the work cannot be optimised away.
//
//     mova_read_speed_driver [--whole] [--resample] FILE
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/recording_stream.hpp"

namespace {

double checksum(const mova::Recording& recording) {
  double sum = recording.t_s.sum();
  for (const mova::ImuSamples& imu : recording.imus) {
    sum += imu.acc.sum() + imu.gyr.sum() + imu.mag.sum();
  }
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  bool whole = false;
  mova::io::ReadOptions options;
  const char* path = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--whole") == 0) {
      whole = true;
    } else if (std::strcmp(argv[i], "--resample") == 0) {
      options.resample = true;
    } else {
      path = argv[i];
    }
  }
  if (path == nullptr) {
    std::fprintf(stderr, "usage: mova_read_speed_driver [--whole] [--resample] FILE\n");
    return 2;
  }
  try {
    long samples = 0;
    double sum = 0.0;
    double last_t = 0.0;
    if (whole) {
      const mova::Recording recording = mova::io::read_recording(path, options);
      samples = static_cast<long>(recording.size());
      sum = checksum(recording);
      last_t = recording.t_s(recording.size() - 1);
    } else {
      mova::io::RecordingStream stream(path, options);
      mova::Recording block;
      while (stream.next(block)) {
        samples += static_cast<long>(block.size());
        sum += checksum(block);
        last_t = block.t_s(block.size() - 1);
      }
    }
    std::printf("%ld samples, %.3f s, checksum %.17g\n", samples, last_t, sum);
  } catch (const mova::Error& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
  return 0;
}
