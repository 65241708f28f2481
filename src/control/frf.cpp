#include "mova/control/frf.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova::control {
namespace {

using detail::got;
using detail::number;
using detail::require;
using Complex = std::complex<double>;

// One cross spectrum per (disturbance channel, signal channel): S[i][j] = S(d_i, x_j).
std::vector<std::vector<signal::CrossSpectrum>> cross_spectra(
    const Eigen::Ref<const Eigen::MatrixXd>& d, const Eigen::Ref<const Eigen::MatrixXd>& x,
    double fs_hz, const signal::WelchOptions& welch) {
  std::vector<std::vector<signal::CrossSpectrum>> out(static_cast<std::size_t>(d.cols()));
  for (Eigen::Index i = 0; i < d.cols(); ++i) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      out[static_cast<std::size_t>(i)].push_back(
          signal::csd(Eigen::VectorXd(d.col(i)), Eigen::VectorXd(x.col(j)), fs_hz, welch));
    }
  }
  return out;
}

Eigen::MatrixXcd at_bin(const std::vector<std::vector<signal::CrossSpectrum>>& s, Eigen::Index k) {
  const auto rows = static_cast<Eigen::Index>(s.size());
  const auto cols = static_cast<Eigen::Index>(s.front().size());
  Eigen::MatrixXcd out(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      out(i, j) = s[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].csd(k);
    }
  }
  return out;
}

}  // namespace

void FrfOptions::validate() const {
  welch.validate();
  detail::require_non_negative(skip_s, "the FRF skip_s [s]",
                               "pass the duration of the start-up transient to leave out, or 0");
  for (const double t : settle_after_s) {
    detail::require_non_negative(t, "an FRF settle_after_s time [s]",
                                 "pass the times at which the excitation changes");
  }
}

FrequencyResponse estimate_frf(const Eigen::Ref<const Eigen::MatrixXd>& d,
                               const Eigen::Ref<const Eigen::MatrixXd>& T,
                               const Eigen::Ref<const Eigen::MatrixXd>& phi, double fs_hz,
                               const Eigen::Ref<const Eigen::VectorXd>& f_hz,
                               Eigen::Index segment_samples, const FrfOptions& options) {
  options.validate();
  detail::require_positive(fs_hz, "the FRF sampling rate fs_hz [Hz]", "pass the rate in Hz");
  const Eigen::Index N = d.rows();
  const Eigen::Index m = d.cols();
  const Eigen::Index n = T.cols();
  if (T.rows() != N || phi.rows() != N) {
    throw InputError("the FRF signals have different lengths: d has " + std::to_string(N) + ", T " +
                         std::to_string(T.rows()) + " and phi " + std::to_string(phi.rows()) +
                         " samples",
                     Location{}, "pass d, T and phi sampled together, one row per sample");
  }
  if (phi.cols() != n || n < 1 || m < 1) {
    throw InputError(
        "the FRF needs as many controller outputs T as inputs phi (at least one) "
        "and at least one disturbance, got d " +
            std::to_string(m) + ", T " + std::to_string(n) + " and phi " +
            std::to_string(phi.cols()) + " column(s)",
        Location{}, "pass one column per channel, T and phi paired (T = -H phi)");
  }
  require(m >= n,
          "the FRF needs at least as many disturbance channels as controller inputs (m >= "
          "n), got m = " +
              std::to_string(m) + " and n = " + std::to_string(n) +
              ": S_dphi is m x n and must have rank n. Fix: excite every input with "
              "its own disturbance channel");
  for (Eigen::Index k = 0; k < f_hz.size(); ++k) {
    require(std::isfinite(f_hz(k)) && f_hz(k) >= 0.0 && f_hz(k) <= 0.5 * fs_hz,
            "the FRF frequency f_hz[" + std::to_string(k) + "] must lie in [0, fs/2] = [0, " +
                number(0.5 * fs_hz) + "] Hz" + got(f_hz(k)) +
                ". Fix: pass the excited frequencies of the multisine");
  }

  signal::WelchOptions welch = options.welch;
  if (welch.segment_samples == 0) {
    require(segment_samples >= 1,
            "the FRF segment_samples must be >= 1 when options.welch.segment_samples is 0" +
                got(static_cast<double>(segment_samples)) +
                ". Fix: pass one period of the multisine in samples (period_s * fs_hz)");
    welch.segment_samples = segment_samples;
  }
  // An FFT as long as the segment: with a segment of one period every excited harmonic is a
  // bin, where zero padding to a power of two would spread it over neighbouring bins.
  if (welch.nfft == 0) welch.nfft = welch.segment_samples;

  const auto skip = static_cast<Eigen::Index>(std::lround(options.skip_s * fs_hz));
  const Eigen::Index used = std::max<Eigen::Index>(0, N - skip);
  if (used < welch.segment_samples) {
    throw InputError(
        "the FRF signals have " + std::to_string(N) + " samples, " + std::to_string(used) +
            " after skipping " + std::to_string(skip) + " (skip_s = " + number(options.skip_s) +
            " s), fewer than one Welch segment of " + std::to_string(welch.segment_samples) +
            " samples",
        Location{}, "record for longer (several periods after the transient) or shorten skip_s");
  }
  const auto dd = d.bottomRows(used);
  const auto TT = T.bottomRows(used);
  const auto pp = phi.bottomRows(used);
  const std::string fix = "remove or interpolate missing samples before estimating the FRF";
  mova::require_finite(dd, "the disturbance d", fix, std::nullopt, skip);
  mova::require_finite(TT, "the controller output T", fix, std::nullopt, skip);
  mova::require_finite(pp, "the controller input phi", fix, std::nullopt, skip);

  // Welch's average over the segments that are kept: each segment's own spectrum (a
  // one-segment Welch estimate), summed; H and the condition number do not depend on the
  // common scale.
  const Eigen::Index L = welch.segment_samples;
  const Eigen::Index step =
      L - static_cast<Eigen::Index>(std::floor(welch.overlap_fraction * static_cast<double>(L)));
  std::vector<Eigen::Index> starts;
  for (Eigen::Index b = 0; b + L <= used; b += std::max<Eigen::Index>(step, 1)) {
    bool settling = false;
    for (const double change : options.settle_after_s) {
      const Eigen::Index c = std::lround(change * fs_hz) - skip;  // in kept samples
      settling = settling || (b + L > c && b < c + L);
    }
    if (!settling) starts.push_back(b);
  }
  if (starts.empty()) {
    throw InputError("no Welch segment of the FRF signals is outside the settling times",
                     Location{}, "record more periods, or give fewer settle_after_s times");
  }
  signal::WelchOptions one = welch;
  std::vector<std::vector<signal::CrossSpectrum>> s_dT, s_dphi;
  for (const Eigen::Index b : starts) {
    auto sT = cross_spectra(dd.middleRows(b, L), TT.middleRows(b, L), fs_hz, one);
    auto sp = cross_spectra(dd.middleRows(b, L), pp.middleRows(b, L), fs_hz, one);
    if (s_dT.empty()) {
      s_dT = std::move(sT);
      s_dphi = std::move(sp);
      continue;
    }
    for (std::size_t i = 0; i < sT.size(); ++i) {
      for (std::size_t j = 0; j < sT[i].size(); ++j) {
        s_dT[i][j].csd += sT[i][j].csd;
        s_dphi[i][j].csd += sp[i][j].csd;
      }
    }
  }
  const signal::CrossSpectrum& first = s_dT.front().front();
  const Eigen::Index bins = first.f_hz.size();

  FrequencyResponse out;
  out.segments = static_cast<Eigen::Index>(starts.size());
  out.f_hz.resize(f_hz.size());
  out.condition.resize(f_hz.size());
  out.H.reserve(static_cast<std::size_t>(f_hz.size()));
  for (Eigen::Index q = 0; q < f_hz.size(); ++q) {
    const Eigen::Index k = std::clamp<Eigen::Index>(
        static_cast<Eigen::Index>(std::lround(f_hz(q) * static_cast<double>(first.nfft) / fs_hz)),
        0, bins - 1);
    out.f_hz(q) = first.f_hz(k);
    const Eigen::MatrixXcd Sdphi = at_bin(s_dphi, k);
    const Eigen::MatrixXcd SdT = at_bin(s_dT, k);
    // (2.44) generalised: S_dT = −S_dφ Hᵀ, solved in the least-squares sense through the SVD,
    // whose singular values also give the condition number of S_dφ.
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(Sdphi, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& sigma = svd.singularValues();
    const double smallest = sigma(n - 1);
    if (smallest > 0.0) {
      out.condition(q) = sigma(0) / smallest;
      out.H.emplace_back(svd.solve(-SdT).transpose());
    } else {
      // d does not reach φ at this bin: H is undetermined.
      out.condition(q) = std::numeric_limits<double>::infinity();
      out.H.emplace_back(
          Eigen::MatrixXcd::Constant(n, n,
                                     Complex(std::numeric_limits<double>::quiet_NaN(),
                                             std::numeric_limits<double>::quiet_NaN())));
    }
  }
  return out;
}

}  // namespace mova::control
