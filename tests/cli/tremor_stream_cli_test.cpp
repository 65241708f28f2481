// mova tremor --spectra-only: the spectra read in blocks equal those of the whole analysis, the
// JSON says what was left out, and -o writes nothing (there is no tremor signal).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cli_support.hpp"

namespace mova {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::mova;
using test::quoted;
using test::read_json;

TEST(CliTremorStream, SpectraOnlyEqualsTheWholeAnalysisSpectra) {
  const test::TempDir dir;
  const fs::path rec = dir / "task.csv";
  ASSERT_EQ(mova("simulate phone-to-ear --seed 3 -o " + quoted(rec), dir).exit_code, 0);
  const CliRun whole = mova("tremor " + quoted(rec) + " --json " + quoted(dir / "whole.json"), dir);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const CliRun only = mova("tremor " + quoted(rec) + " --spectra-only --json " +
                               quoted(dir / "spectra.json") + " -o " + quoted(dir / "sig.csv"),
                           dir);
  ASSERT_EQ(only.exit_code, 0) << only.err;
  EXPECT_NE(only.out.find("no tremor signal written"), std::string::npos) << only.out;
  EXPECT_FALSE(fs::exists(dir / "sig.csv"));
  const nlohmann::json w = read_json(dir / "whole.json");
  const nlohmann::json s = read_json(dir / "spectra.json");
  EXPECT_EQ(s["samples"], w["samples"]);
  EXPECT_TRUE(s["cycles"].empty());
  EXPECT_TRUE(s["d_mean_mm"].is_null());
  EXPECT_TRUE(s["postural"].is_null());
  ASSERT_FALSE(s["warnings"].empty());
  EXPECT_EQ(s["warnings"][0]["code"], "spectra_only");
  for (const char* axis : {"acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"}) {
    const auto& a = s["spectral"][axis];
    const auto& b = w["spectral"][axis];
    EXPECT_EQ(a["dominant_frequency_hz"], b["dominant_frequency_hz"]) << axis;
    EXPECT_NEAR(a["power"].get<double>(), b["power"].get<double>(),
                1e-12 * b["power"].get<double>())
        << axis;
    ASSERT_EQ(a["psd"]["density"].size(), b["psd"]["density"].size());
    double peak = 0.0;
    for (const auto& v : b["psd"]["density"]) peak = std::max(peak, v.get<double>());
    for (std::size_t k = 0; k < b["psd"]["density"].size(); ++k) {
      EXPECT_NEAR(a["psd"]["density"][k].get<double>(), b["psd"]["density"][k].get<double>(),
                  1e-12 * peak)
          << axis << " bin " << k;
    }
  }
}

}  // namespace
}  // namespace mova
