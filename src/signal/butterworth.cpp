#include "mova/signal/butterworth.hpp"
#include "mova/core/format.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "checks.hpp"

namespace mova::signal {
namespace {

using Complex = std::complex<double>;
using Roots = std::vector<Complex>;

constexpr double kPi = std::numbers::pi;
constexpr int kMaxOrder = 10;

// Zeros, poles and gain of a transfer function k·Π(s − z)/Π(s − p).
struct Zpk {
  Roots z;
  Roots p;
  double k = 1.0;
};

bool is_real(const Complex& c) { return c.imag() == 0.0; }

std::ptrdiff_t count_real(const Roots& r) {
  return std::count_if(r.begin(), r.end(), [](const Complex& c) { return is_real(c); });
}

Complex product(const Roots& r, double offset) {  // Π(offset − r)
  Complex acc(1.0, 0.0);
  for (const Complex& c : r) acc *= Complex(offset, 0.0) - c;
  return acc;
}

// Analog Butterworth low-pass prototype of cutoff 1 rad/s: no zeros, N poles equally spaced on
// the left half of the unit circle, −exp(iπm/(2N)) for m = −N+1, −N+3, …, N−1 (m = 0, the real
// pole of an odd order, comes out as exactly −1).
Zpk analog_prototype(int order) {
  Zpk f;
  for (int m = -order + 1; m < order; m += 2) {
    const double theta = kPi * static_cast<double>(m) / (2.0 * static_cast<double>(order));
    f.p.push_back(-Complex(std::cos(theta), std::sin(theta)));
  }
  return f;
}

// s → s/wo: the cutoff moves to wo; the gain is kept at DC (k·wo^(#p − #z)).
void lowpass_to_lowpass(Zpk& f, double wo) {
  const auto degree = static_cast<int>(f.p.size() - f.z.size());
  for (Complex& z : f.z) z *= wo;
  for (Complex& p : f.p) p *= wo;
  f.k *= std::pow(wo, degree);
}

// s → wo/s: roots are inverted about the circle of radius wo, zeros at infinity move to the
// origin; the gain is kept at high frequency (k·Π(−z)/Π(−p)).
void lowpass_to_highpass(Zpk& f, double wo) {
  const std::size_t degree = f.p.size() - f.z.size();
  f.k *= (product(f.z, 0.0) / product(f.p, 0.0)).real();
  for (Complex& z : f.z) z = Complex(wo, 0.0) / z;
  for (Complex& p : f.p) p = Complex(wo, 0.0) / p;
  f.z.insert(f.z.end(), degree, Complex(0.0, 0.0));
}

// Bilinear transform s = 2·fs·(z − 1)/(z + 1): a root r maps to (2fs + r)/(2fs − r), zeros at
// infinity to Nyquist (z = −1); the gain is corrected by Π(2fs − z)/Π(2fs − p).
void bilinear(Zpk& f, double fs) {
  const double fs2 = 2.0 * fs;
  const std::size_t degree = f.p.size() - f.z.size();
  f.k *= (product(f.z, fs2) / product(f.p, fs2)).real();
  for (Complex& z : f.z) z = (fs2 + z) / (fs2 - z);
  for (Complex& p : f.p) p = (fs2 + p) / (fs2 - p);
  f.z.insert(f.z.end(), degree, Complex(-1.0, 0.0));
}

// A stable insertion sort: at most 2·10 roots, and unlike std::stable_sort it needs no temporary
// buffer (whose nothrow allocation GCC 12's ASan reports as an alloc-dealloc mismatch).
template <typename It, typename Less>
void stable_sort_small(It first, It last, Less less) {
  for (It i = first; i != last; ++i) {
    for (It j = i; j != first && less(*j, *(j - 1)); --j) std::iter_swap(j, j - 1);
  }
}

// Split roots into one representative (positive imaginary part, the pair averaged) of each
// complex-conjugate pair, sorted by real part and then |imag|, followed by the real roots in
// ascending order (their imaginary part set to exactly 0). This is the canonical order the
// section pairing below works on (SciPy's _cplxreal), so ties are broken the same way.
Roots conjugate_pairs_then_reals(Roots r) {
  const double tol = 100.0 * std::numeric_limits<double>::epsilon();
  stable_sort_small(r.begin(), r.end(), [](const Complex& a, const Complex& b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return std::abs(a.imag()) < std::abs(b.imag());
  });
  Roots reals;
  Roots upper;
  Roots lower;
  for (const Complex& c : r) {
    if (std::abs(c.imag()) <= tol * std::abs(c)) {
      reals.emplace_back(c.real(), 0.0);
    } else if (c.imag() > 0.0) {
      upper.push_back(c);
    } else {
      lower.push_back(c);
    }
  }
  MOVA_ENSURE(upper.size() == lower.size(), "a complex root has no conjugate");
  // Within runs of (nearly) equal real part, order by |imag| so that conjugates line up.
  const auto by_abs_imag = [](const Complex& a, const Complex& b) {
    return std::abs(a.imag()) < std::abs(b.imag());
  };
  std::size_t start = 0;
  while (start < upper.size()) {
    std::size_t stop = start + 1;
    while (stop < upper.size() &&
           upper[stop].real() - upper[stop - 1].real() <= tol * std::abs(upper[stop - 1])) {
      ++stop;
    }
    if (stop - start > 1) {
      const auto first = static_cast<std::ptrdiff_t>(start);
      const auto last = static_cast<std::ptrdiff_t>(stop);
      stable_sort_small(upper.begin() + first, upper.begin() + last, by_abs_imag);
      stable_sort_small(lower.begin() + first, lower.begin() + last, by_abs_imag);
    }
    start = stop;
  }
  Roots out;
  for (std::size_t i = 0; i < upper.size(); ++i) {
    MOVA_ENSURE(std::abs(upper[i] - std::conj(lower[i])) <= tol * std::abs(lower[i]),
                "a complex root has no conjugate");
    out.push_back((upper[i] + std::conj(lower[i])) / 2.0);
  }
  out.insert(out.end(), reals.begin(), reals.end());
  return out;
}

// Index of the root closest to the unit circle (the first one on a tie), among all roots or
// only the real ones; -1 if there is none.
std::ptrdiff_t index_worst(const Roots& r, bool real_only) {
  std::ptrdiff_t best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (real_only && !is_real(r[i])) continue;
    const double d = std::abs(1.0 - std::abs(r[i]));
    if (best < 0 || d < best_distance) {
      best = static_cast<std::ptrdiff_t>(i);
      best_distance = d;
    }
  }
  return best;
}

enum class Kind { kAny, kReal, kComplex };

// Removes and returns the root of `r` nearest to `to` among those of the given kind.
Complex take_nearest(Roots& r, const Complex& to, Kind kind) {
  std::ptrdiff_t best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.size(); ++i) {
    if ((kind == Kind::kReal && !is_real(r[i])) || (kind == Kind::kComplex && is_real(r[i]))) {
      continue;
    }
    const double d = std::abs(r[i] - to);
    if (best < 0 || d < best_distance) {
      best = static_cast<std::ptrdiff_t>(i);
      best_distance = d;
    }
  }
  MOVA_ENSURE(best >= 0, "no root of the requested kind is left to pair");
  const Complex c = r[static_cast<std::size_t>(best)];
  r.erase(r.begin() + best);
  return c;
}

Complex take(Roots& r, std::ptrdiff_t i) {
  const Complex c = r[static_cast<std::size_t>(i)];
  r.erase(r.begin() + i);
  return c;
}

// Real coefficients of Π(x − r) for up to two roots (a conjugate pair or reals), highest
// power first, right-aligned in 3 slots: [0 0 1], [0 1 −r], [1 −(r1+r2) r1·r2].
Eigen::Vector3d monic_polynomial(const Roots& r) {
  Eigen::Vector3d c(0.0, 0.0, 1.0);
  if (r.size() == 1) {
    c << 0.0, 1.0, -r[0].real();
  } else if (r.size() == 2) {
    c << 1.0, (-r[0] - r[1]).real(), ((-r[0]) * (-r[1])).real();
  }
  return c;
}

Eigen::Matrix<double, 1, 6> section(const Roots& zeros, const Roots& poles) {
  Eigen::Matrix<double, 1, 6> row;
  row << monic_polynomial(zeros).transpose(), monic_polynomial(poles).transpose();
  return row;
}

// Group the digital zeros and poles into second-order sections with SciPy's 'nearest' pairing:
// repeatedly take the remaining pole closest to the unit circle (with its conjugate, or with
// the next-closest real pole) and the zeros nearest to it, filling the sections from the last
// to the first; the gain goes into the first section.
Sos zpk_to_sos(Zpk f) {
  if (f.z.empty() && f.p.empty()) {
    Sos sos(1, 6);
    sos << f.k, 0.0, 0.0, 1.0, 0.0, 0.0;
    return sos;
  }
  const std::size_t n = std::max(f.z.size(), f.p.size());
  f.z.resize(n, Complex(0.0, 0.0));
  f.p.resize(n, Complex(0.0, 0.0));
  const auto n_sections = static_cast<Eigen::Index>((n + 1) / 2);
  if (n % 2 == 1) {
    f.z.emplace_back(0.0, 0.0);
    f.p.emplace_back(0.0, 0.0);
  }
  Roots z = conjugate_pairs_then_reals(f.z);
  Roots p = conjugate_pairs_then_reals(f.p);
  const Complex origin(0.0, 0.0);

  Sos sos(n_sections, 6);
  for (Eigen::Index si = n_sections - 1; si >= 0; --si) {
    const Complex p1 = take(p, index_worst(p, false));
    const std::ptrdiff_t real_poles_left = count_real(p);
    if (is_real(p1) && real_poles_left == 0) {
      // The last real pole: a first-order section (padded with a pole and a zero at 0).
      const Complex z1 = take_nearest(z, p1, Kind::kReal);
      sos.row(si) = section({z1, origin}, {p1, origin});
    } else if (p.size() + 1 == z.size() && !is_real(p1) && real_poles_left == 1 &&
               count_real(z) == 1) {
      // One real pole and one real zero are left for later: this pair must take complex zeros.
      const Complex z1 = take_nearest(z, p1, Kind::kComplex);
      sos.row(si) = section({z1, std::conj(z1)}, {p1, std::conj(p1)});
    } else {
      const Complex p2 = is_real(p1) ? take(p, index_worst(p, true)) : std::conj(p1);
      if (z.empty()) {
        sos.row(si) = section({}, {p1, p2});
        continue;
      }
      const Complex z1 = take_nearest(z, p1, Kind::kAny);
      if (!is_real(z1)) {
        sos.row(si) = section({z1, std::conj(z1)}, {p1, p2});
      } else if (!z.empty()) {
        const Complex z2 = take_nearest(z, p1, Kind::kReal);
        sos.row(si) = section({z1, z2}, {p1, p2});
      } else {
        sos.row(si) = section({z1}, {p1, p2});
      }
    }
  }
  MOVA_ENSURE(p.empty() && z.empty(), "every pole and zero is placed in a section");
  sos.row(0).head<3>() *= f.k;
  return sos;
}

void validate_sos(const Sos& sos) {
  if (sos.rows() < 1) {
    throw ConfigError(
        "the filter has no second-order sections. Fix: design one with butterworth()");
  }
  if (!sos.allFinite()) {
    throw ConfigError(
        "the filter sections have a non-finite coefficient. Fix: check the filter design");
  }
  for (Eigen::Index s = 0; s < sos.rows(); ++s) {
    if (sos(s, 3) != 1.0) {
      throw ConfigError("section " + std::to_string(s) +
                        " of the filter has a0 = " + format_number(sos(s, 3)) +
                        " (must be 1). Fix: divide the section's six coefficients by its a0");
    }
  }
}

// Run the cascade over y (in place), forward or backward, from the given state (transposed
// direct form II, two state values per section; consumed).
void cascade(const Sos& sos, Eigen::MatrixX2d& state, Eigen::VectorXd& y, bool backward) {
  const Eigen::Index n = y.size();
  const Eigen::Index n_sections = sos.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double& sample = y(backward ? n - 1 - j : j);
    double in = sample;
    for (Eigen::Index s = 0; s < n_sections; ++s) {
      const double out = sos(s, 0) * in + state(s, 0);
      state(s, 0) = sos(s, 1) * in - sos(s, 4) * out + state(s, 1);
      state(s, 1) = sos(s, 2) * in - sos(s, 5) * out;
      in = out;
    }
    sample = in;
  }
}

}  // namespace

Sos butterworth(int order, double cutoff_hz, double fs_hz, bool highpass) {
  if (order < 1 || order > kMaxOrder) {
    throw ConfigError("Butterworth order must be between 1 and " + std::to_string(kMaxOrder) +
                      ", got " + std::to_string(order) +
                      ". Fix: use an order of 1 to 10 (the tremor pipeline uses 4)");
  }
  if (!(std::isfinite(fs_hz) && fs_hz > 0.0)) {
    throw ConfigError("Butterworth sampling rate must be finite and > 0 Hz, got " +
                      format_number(fs_hz) + ". Fix: pass the sampling rate in Hz");
  }
  const double wn = 2.0 * cutoff_hz / fs_hz;  // cutoff as a fraction of Nyquist
  if (!(std::isfinite(cutoff_hz) && wn > 0.0 && wn < 1.0)) {
    throw ConfigError("Butterworth cutoff must satisfy 0 < cutoff < fs/2 = " +
                      format_number(0.5 * fs_hz) + " Hz, got " + format_number(cutoff_hz) +
                      " Hz. Fix: pass the cutoff in Hz, below the Nyquist frequency");
  }
  // Pre-warp in SciPy's normalisation (sampling rate 2, Nyquist 1) so that the digital filter
  // has its −3 dB point exactly at the cutoff.
  constexpr double kFs = 2.0;
  const double warped = 2.0 * kFs * std::tan(kPi * wn / kFs);
  Zpk f = analog_prototype(order);
  if (highpass) {
    lowpass_to_highpass(f, warped);
  } else {
    lowpass_to_lowpass(f, warped);
  }
  bilinear(f, kFs);
  return zpk_to_sos(std::move(f));
}

Eigen::Index sosfiltfilt_padlen(const Sos& sos) {
  const Eigen::Index n_sections = sos.rows();
  const Eigen::Index b2_zero = (sos.col(2).array() == 0.0).count();
  const Eigen::Index a2_zero = (sos.col(5).array() == 0.0).count();
  return 3 * (2 * n_sections + 1 - std::min(b2_zero, a2_zero));
}

Eigen::MatrixX2d sosfilt_zi(const Sos& sos) {
  validate_sos(sos);
  Eigen::MatrixX2d zi(sos.rows(), 2);
  double scale = 1.0;  // DC gain of the sections before this one
  for (Eigen::Index s = 0; s < sos.rows(); ++s) {
    const double b0 = sos(s, 0);
    const double b1 = sos(s, 1);
    const double b2 = sos(s, 2);
    const double a1 = sos(s, 4);
    const double a2 = sos(s, 5);
    // Steady state of zi = A·zi + B·x for x = 1: A = companion(a)ᵀ = [[−a1, 1], [−a2, 0]],
    // B = b[1:] − a[1:]·b0.
    Eigen::Matrix2d i_minus_a;
    i_minus_a << 1.0 + a1, -1.0, a2, 1.0;
    const Eigen::Vector2d rhs(b1 - a1 * b0, b2 - a2 * b0);
    const Eigen::Vector2d state = i_minus_a.partialPivLu().solve(rhs);
    zi.row(s) = scale * state.transpose();
    scale *= (b0 + b1 + b2) / (sos(s, 3) + a1 + a2);
  }
  return zi;
}

Eigen::MatrixXd sosfiltfilt(const Sos& sos, const Eigen::Ref<const Eigen::MatrixXd>& x) {
  validate_sos(sos);
  const Eigen::Index n = x.rows();
  const Eigen::Index pad = sosfiltfilt_padlen(sos);
  detail::require_length(n, pad + 1, "the signal to filter (sosfiltfilt)",
                         "pass at least " + std::to_string(pad + 1) +
                             " samples: the odd extension reflects " + std::to_string(pad) +
                             " samples about each end sample; or use a lower filter order");
  require_finite(x, "the signal to filter", detail::kMissingSamplesFix);
  const Eigen::MatrixX2d zi = sosfilt_zi(sos);
  Eigen::MatrixXd y(n, x.cols());
  Eigen::VectorXd ext(n + 2 * pad);
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const auto col = x.col(c);
    const double first = col(0);
    const double last = col(n - 1);
    for (Eigen::Index j = 0; j < pad; ++j) {
      ext(j) = 2.0 * first - col(pad - j);             // 2·x0 − x[pad], …, 2·x0 − x[1]
      ext(pad + n + j) = 2.0 * last - col(n - 2 - j);  // 2·x[n−1] − x[n−2], …
    }
    ext.segment(pad, n) = col;
    Eigen::MatrixX2d state = zi * ext(0);
    cascade(sos, state, ext, false);
    state = zi * ext(ext.size() - 1);
    cascade(sos, state, ext, true);
    y.col(c) = ext.segment(pad, n);
  }
  return y;
}

}  // namespace mova::signal
