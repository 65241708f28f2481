// The enum-name tables of core/enum_names.hpp: every public enum prints the names it printed
// before the tables existed (the expected lists below are the strings of the switch statements,
// Python dictionaries and CLI option checks they replaced), parses them back, and rejects an
// unknown name with a message listing the accepted ones.
#include "mova/core/enum_names.hpp"

#include <gtest/gtest.h>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mova/calibration/accelerometer.hpp"
#include "mova/calibration/likelihood.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/hand.hpp"
#include "mova/core/plausibility.hpp"
#include "mova/core/recording.hpp"
#include "mova/joint/joint_centre.hpp"
#include "mova/orientation/options.hpp"
#include "mova/signal/detrend.hpp"
#include "mova/signal/savgol.hpp"
#include "mova/signal/welch.hpp"
#include "mova/sim/phone_task.hpp"
#include "mova/sim/two_link.hpp"
#include "mova/sysid/regressors.hpp"
#include "mova/tremor/cycles.hpp"
#include "mova/tremor/tremor_signal.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

// Every value of E with its printed name, in the table's order; the table must list exactly
// these printed names, each value must print it (to_string and enum_name) and parse back.
template <NamedEnum E>
void expect_round_trip(const std::vector<std::pair<E, std::string>>& expected) {
  SCOPED_TRACE(std::string(enum_names(E{}).noun));
  std::vector<std::string> printed;
  for (const auto& [value, name] : expected) {
    EXPECT_EQ(to_string(value), name);
    EXPECT_EQ(enum_name(value), name);
    EXPECT_EQ(parse_enum<E>(name), value) << name;
    printed.push_back(name);
  }
  EXPECT_EQ(enum_printed_names<E>(), printed);
  // Every table entry (aliases too) parses to a value that prints one of the names above.
  for (const auto& entry : enum_names(E{}).entries) {
    EXPECT_EQ(parse_enum<E>(entry.name), entry.value) << entry.name;
  }
}

TEST(EnumNames, EveryPublicEnumRoundTrips) {
  expect_round_trip<NavFrame>(
      {{NavFrame::kEnu, "enu"}, {NavFrame::kNwu, "nwu"}, {NavFrame::kNed, "ned"}});
  expect_round_trip<Hand>(
      {{Hand::kRight, "right"}, {Hand::kLeft, "left"}, {Hand::kUnknown, "unknown"}});
  expect_round_trip<AccUnit>({{AccUnit::kMetersPerSecond2, "m_s2"}, {AccUnit::kCounts, "counts"}});
  expect_round_trip<GyrUnit>({{GyrUnit::kRadPerSecond, "rad_s"}, {GyrUnit::kCounts, "counts"}});
  expect_round_trip<MagUnit>({{MagUnit::kMicroTesla, "uT"}, {MagUnit::kArbitrary, "au"}});
  expect_round_trip<GyrUnitVerdict>({{GyrUnitVerdict::kUndecided, "undecided"},
                                     {GyrUnitVerdict::kConsistent, "consistent"},
                                     {GyrUnitVerdict::kRadPerSecondAsDeg, "rad_s_read_as_deg_s"},
                                     {GyrUnitVerdict::kDegPerSecondAsRad, "deg_s_read_as_rad_s"},
                                     {GyrUnitVerdict::kOtherScale, "other_scale"}});
  expect_round_trip<signal::DetrendType>({{signal::DetrendType::kNone, "none"},
                                          {signal::DetrendType::kConstant, "constant"},
                                          {signal::DetrendType::kLinear, "linear"}});
  expect_round_trip<signal::WindowType>(
      {{signal::WindowType::kHammingSymmetric, "hamming_symmetric"},
       {signal::WindowType::kHammingPeriodic, "hamming"},
       {signal::WindowType::kHannSymmetric, "hann_symmetric"},
       {signal::WindowType::kHannPeriodic, "hann"},
       {signal::WindowType::kRectangular, "boxcar"}});
  expect_round_trip<signal::SpectralScaling>({{signal::SpectralScaling::kDensity, "density"},
                                              {signal::SpectralScaling::kSpectrum, "spectrum"}});
  expect_round_trip<signal::SavgolMode>({{signal::SavgolMode::kInterp, "interp"},
                                         {signal::SavgolMode::kMirror, "mirror"},
                                         {signal::SavgolMode::kNearest, "nearest"},
                                         {signal::SavgolMode::kConstant, "constant"},
                                         {signal::SavgolMode::kWrap, "wrap"}});
  expect_round_trip<joint::JointMethod>({{joint::JointMethod::kLeastSquares, "ls"},
                                         {joint::JointMethod::kSumOfSquares, "ss"},
                                         {joint::JointMethod::kSumOfAbsolute, "sa"},
                                         {joint::JointMethod::kIrls, "irls"}});
  expect_round_trip<sim::TwoLinkMotion>({{sim::TwoLinkMotion::kRandom, "random"},
                                         {sim::TwoLinkMotion::kSwingPlane, "swing-plane"},
                                         {sim::TwoLinkMotion::kCircles, "circles"}});
  expect_round_trip<sysid::BasisKind>({{sysid::BasisKind::kLaplace, "laplace"},
                                       {sysid::BasisKind::kFourier, "fourier"},
                                       {sysid::BasisKind::kNone, "none"}});
  expect_round_trip<calibration::DerivativeMethod>(
      {{calibration::DerivativeMethod::kExact, "exact"},
       {calibration::DerivativeMethod::kFiniteDifference, "finite-difference"}});
  expect_round_trip<calibration::Termination>(
      {{calibration::Termination::kNewtonDecrement, "newton-decrement"},
       {calibration::Termination::kLineSearchFailed, "line-search-failed"},
       {calibration::Termination::kMaxIterations, "max-iterations"}});
  expect_round_trip<calibration::AccSampleSelection>(
      {{calibration::AccSampleSelection::kAuto, "auto"},
       {calibration::AccSampleSelection::kAll, "all"},
       {calibration::AccSampleSelection::kStill, "still"}});
  expect_round_trip<calibration::CalibrationStart>(
      {{calibration::CalibrationStart::kIdentity, "identity"},
       {calibration::CalibrationStart::kSphere, "sphere"},
       {calibration::CalibrationStart::kAxisAlignedEllipsoid, "axis-aligned-ellipsoid"},
       {calibration::CalibrationStart::kEllipsoid, "ellipsoid"}});
  expect_round_trip<calibration::CalibrationStatus>(
      {{calibration::CalibrationStatus::kOk, "ok"},
       {calibration::CalibrationStatus::kNotConverged, "not-converged"},
       {calibration::CalibrationStatus::kIllConditioned, "ill-conditioned"},
       {calibration::CalibrationStatus::kInconsistent, "inconsistent"}});
  expect_round_trip<tremor::VoluntaryFilter>(
      {{tremor::VoluntaryFilter::kSavitzkyGolay, "savgol"},
       {tremor::VoluntaryFilter::kButterworth, "butterworth"}});
  expect_round_trip<orientation::MagnetometerUse>(
      {{orientation::MagnetometerUse::kNone, "none"},
       {orientation::MagnetometerUse::kInitialHeading, "initial-heading"},
       {orientation::MagnetometerUse::kHeading, "heading"},
       {orientation::MagnetometerUse::kVector, "vector"}});
  expect_round_trip<orientation::InitialPose>(
      {{orientation::InitialPose::kStationary, "stationary"},
       {orientation::InitialPose::kIdentity, "identity"}});
}

// The spellings Python and the hand orders accepted before the tables: aliases parse, never print.
TEST(EnumNames, AliasesParseButAreNotPrinted) {
  EXPECT_EQ(parse_enum<signal::DetrendType>("false"), signal::DetrendType::kNone);
  EXPECT_EQ(parse_enum<signal::WindowType>("hamming_periodic"),
            signal::WindowType::kHammingPeriodic);
  EXPECT_EQ(parse_enum<signal::WindowType>("hann_periodic"), signal::WindowType::kHannPeriodic);
  EXPECT_EQ(parse_enum<signal::WindowType>("rectangular"), signal::WindowType::kRectangular);
  EXPECT_EQ(parse_enum<Hand>("r"), Hand::kRight);
  EXPECT_EQ(parse_enum<Hand>("l"), Hand::kLeft);
  EXPECT_EQ(to_string(signal::WindowType::kRectangular), "boxcar");
  EXPECT_EQ(enum_name_choices<signal::DetrendType>(), "none, constant or linear");
}

TEST(EnumNames, UnknownNameListsTheAcceptedOnes) {
  try {
    (void)parse_enum<NavFrame>("up");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    // The exact text the frame parser gave before the tables (and the CLI tests still expect).
    EXPECT_STREQ(e.what(), "unknown navigation frame 'up'. Fix: use enu, nwu or ned");
  }
  test::expect_config_error([] { (void)parse_enum<sysid::BasisKind>("splines"); },
                            {"unknown basis 'splines'", "laplace, fourier or none"});
  test::expect_config_error([] { (void)parse_enum<signal::WindowType>("Hann"); },
                            {"unknown window 'Hann'",
                             "hamming_symmetric, hamming, hann_symmetric, "
                             "hann or boxcar"});
  // Names are exact: no case folding, no trimming (parse_hands folds case itself).
  EXPECT_FALSE(find_enum<joint::JointMethod>("LS").has_value());
  EXPECT_FALSE(find_enum<joint::JointMethod>(" ls").has_value());
  EXPECT_EQ(find_enum<joint::JointMethod>("sa"), joint::JointMethod::kSumOfAbsolute);
}

// A value outside the enum (an integer cast into it) prints "unknown" instead of reading past
// the table.
TEST(EnumNames, ValueOutsideTheEnumPrintsUnknown) {
  EXPECT_EQ(to_string(static_cast<NavFrame>(17)), "unknown");
}

// The one Hand of core is the type both the simulator and the tremor analysis use.
TEST(EnumNames, OneHandForSimAndTremor) {
  static_assert(std::is_same_v<sim::Hand, tremor::Hand>);
  static_assert(std::is_same_v<sim::Hand, Hand>);
  EXPECT_EQ(enum_name(Hand::kLeft), "left");
  EXPECT_EQ(tremor::parse_hands("R, left")[0], sim::Hand::kRight);
  test::expect_config_error([] { (void)tremor::parse_hands("right,unknown"); },
                            {"unknown hand 'unknown'", "right,left"});
}

// The tables are usable at compile time.
static_assert(enum_name(NavFrame::kNed) == "ned");
static_assert(find_enum<orientation::MagnetometerUse>("initial-heading") ==
              orientation::MagnetometerUse::kInitialHeading);
static_assert(!find_enum<orientation::MagnetometerUse>("compass").has_value());

}  // namespace
}  // namespace mova
