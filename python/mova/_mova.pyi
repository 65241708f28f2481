"""Type stubs of mova's C++ extension (pybind11), for mypy and editors.

Conventions (docs/conventions.md, docs/python.md): SI units (m/s², rad/s, µT, s, Hz, m);
arrays are float64 NumPy arrays with samples on axis 0 ((N, 3) for a 3-axis sensor);
quaternions are [w x y z] and ``q_ns`` maps sensor-frame vectors to the navigation frame
('enu' x east, y north, z up; 'nwu'; 'ned'). Inputs marked ArrayLike accept anything
``numpy.asarray`` turns into float64 of the right shape. Results documented as dicts keep
dict access (``r["q_ns"]``).

Written from the module's pybind11 signatures (python/bind_*.cpp) and checked against the
module by tests/python/test_stubs.py.
"""

import os
from typing import Any, Dict, List, Optional, Protocol, Tuple, Union, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

class _Imu(Protocol):
    """One sensor of a recording: arrays (N, 3) in m/s², rad/s, µT (or None) and their units."""

    acc: Optional[NDArray[np.float64]]
    gyr: Optional[NDArray[np.float64]]
    mag: Optional[NDArray[np.float64]]
    acc_unit: str
    gyr_unit: str
    mag_unit: str

class _Recording(Protocol):
    """What read_recording, resample, crop, split and the simulators' recordings return.

    t_s (N,) [s]; acc, gyr, mag (N, 3) of the first IMU in m/s², rad/s, µT, sensor frame
    (None when the file has no such sensor); imus: one entry per sensor; extra: name → (N,).
    """

    t_s: NDArray[np.float64]
    acc: Optional[NDArray[np.float64]]
    gyr: Optional[NDArray[np.float64]]
    mag: Optional[NDArray[np.float64]]
    imus: List[_Imu]
    extra: Dict[str, NDArray[np.float64]]
    nominal_rate_hz: float
    resampled: bool
    source: str
    format: str
    notes: List[str]
    time_from_file: bool
    streams: List[Any]

class AllanDeviation:
    """Overlapping Allan deviation of one axis"""
    @property
    def tau_s(self) -> NDArray[np.float64]:
        ...
    @property
    def cluster_size(self) -> NDArray[np.int32]:
        ...
    @property
    def adev(self) -> NDArray[np.float64]:
        ...
    @property
    def adev_sigma(self) -> NDArray[np.float64]:
        ...
    @property
    def noise_density(self) -> Optional[float]:
        ...
    @property
    def bias_instability(self) -> Optional[float]:
        ...
    @property
    def tau_at_minimum_s(self) -> float:
        ...
    @property
    def rate_random_walk(self) -> Optional[float]:
        ...
    @property
    def rate_hz(self) -> float:
        ...
    @property
    def samples(self) -> int:
        ...
    def brief_report(self, unit: str = ...) -> str:
        ...

class AllanOptions:
    def __init__(self) -> None:
        ...
    points_per_decade: int
    max_cluster_fraction: float
    slope_tolerance: float
    def validate(self) -> None:
        ...

class AxisStatistics:
    """Per-axis sample statistics, thesis (3.10)-(3.12)"""
    @property
    def mean(self) -> NDArray[np.float64]:
        ...
    @property
    def variance(self) -> NDArray[np.float64]:
        ...
    @property
    def covariance(self) -> NDArray[np.float64]:
        ...
    @property
    def std(self) -> NDArray[np.float64]:
        ...
    @property
    def count(self) -> int:
        ...
    @property
    def begin(self) -> int:
        ...
    @property
    def end(self) -> int:
        ...
    def brief_report(self, unit: str = ...) -> str:
        ...

class Error(ValueError):
    """Bad data or settings: the C++ InputError / ConfigError message (what, where, what to do)."""

class IdentifiedModel:
    """An identified predictor y(t) = Theta phi(t) + Z gamma(t)."""
    @property
    def theta(self) -> NDArray[np.float64]:
        """ny x nphi: columns y(t-1)..y(t-na), x(t-nk)..x(t-nk-nb+1), 1"""
    @property
    def z(self) -> NDArray[np.float64]:
        """ny x ngamma"""
    @property
    def nz(self) -> int:
        """latent parameters ny * ngamma"""
    @property
    def nonzero(self) -> int:
        """||Z||_0"""
    @property
    def max_lag(self) -> int:
        ...
    @property
    def inputs(self) -> int:
        ...
    @property
    def outputs(self) -> int:
        ...
    @property
    def basis(self) -> LatentBasis:
        ...
    @property
    def training_samples(self) -> int:
        ...
    @property
    def training_clamped(self) -> int:
        ...
    @property
    def phi_gram_condition(self) -> float:
        ...
    def to_json(self) -> Dict[str, Any]:
        """The model file's content as a dict (config, Theta, Z, nz, nonzero, basis, training)."""

class LatentBasis:
    """Tensor-product basis gamma(v) on the box centre +- half_width (j_1 fastest): 'laplace' (sin(pi j (s + L) / (2L)) / sqrt(L)) or 'fourier'; M^D functions."""
    def __init__(self, kind: str, functions: int, centre: ArrayLike, half_width: ArrayLike) -> None:
        ...
    @staticmethod
    def fit(kind: str, functions: int, samples: Any, scale: float = ...) -> LatentBasis:
        """Centre = the column means of samples (rows are samples), half-width = scale * the largest deviation from it."""
    def evaluate(self, v: Any, return_clamped: bool = ...) -> Any:
        """gamma(v) for one point (D entries) or for each row of an N x D array; with return_clamped also whether a variable was outside the box (clamped to its edge)."""
    @property
    def kind(self) -> str:
        ...
    @property
    def functions(self) -> int:
        ...
    @property
    def dimension(self) -> int:
        ...
    @property
    def size(self) -> int:
        ...
    @property
    def centre(self) -> NDArray[np.float64]:
        ...
    @property
    def half_width(self) -> NDArray[np.float64]:
        ...

class Lava:
    """Recursive LAVA (docs/identification.md): y(t) = Theta phi(t) + Z gamma(t), Theta by recursive least squares from P(0) = initial_covariance * I, Z sparse by cyclic coordinate descent after each sample."""
    def __init__(self, n_phi: int, n_gamma: int, n_outputs: int = ..., sweeps: int = ..., initial_covariance: float = ...) -> None:
        ...
    def update(self, phi: Any, gamma: Any, y: Any) -> None:
        """One sample: phi(t), gamma(t) (None when n_gamma = 0) and the output y(t)."""
    @property
    def theta(self) -> NDArray[np.float64]:
        """Theta = Theta_bar - Z H^T (ny x nphi)"""
    @property
    def z(self) -> NDArray[np.float64]:
        """Z (ny x ngamma)"""
    @property
    def samples(self) -> int:
        """samples seen"""
    @property
    def phi_gram(self) -> NDArray[np.float64]:
        """sum of phi phi^T"""
    @property
    def latent_gram(self) -> NDArray[np.float64]:
        """the latent residual Gram T (ngamma x ngamma)"""

class ModelResponse:
    """A free-run simulation or one-step prediction."""
    @property
    def output(self) -> NDArray[np.float64]:
        """N x ny; rows before init are the measured outputs"""
    @property
    def init(self) -> int:
        ...
    @property
    def clamped(self) -> int:
        """samples with a latent variable outside the basis' box"""
    @property
    def diverged_at(self) -> int:
        """first sample whose output was not finite, -1 when none (NaN from there)"""

class StationaryOptions:
    """Options of detect_stationary (SI units)"""
    def __init__(self) -> None:
        ...
    window_s: float
    gyr_norm_std_max_rad_s: float
    gyr_norm_mean_max_rad_s: float
    acc_std_max_m_s2: float
    min_duration_s: float
    max_gap_s: float
    def validate(self) -> None:
        ...

class StationaryResult:
    @property
    def segments(self) -> List[StationarySegment]:
        ...
    @property
    def gyr_norm_std(self) -> NDArray[np.float64]:
        ...
    @property
    def acc_std(self) -> NDArray[np.float64]:
        ...
    @property
    def window_samples(self) -> int:
        ...
    @property
    def rate_hz(self) -> float:
        ...
    @property
    def used_acc(self) -> bool:
        ...
    @property
    def used_gyr(self) -> bool:
        ...
    @property
    def stationary_duration_s(self) -> float:
        ...
    def brief_report(self) -> str:
        ...

class StationarySegment:
    """Stationary samples [begin, end)"""
    @property
    def begin(self) -> int:
        ...
    @property
    def end(self) -> int:
        ...
    @property
    def begin_s(self) -> float:
        ...
    @property
    def end_s(self) -> float:
        ...
    @property
    def duration_s(self) -> float:
        ...

def allan_deviation(y: ArrayLike, rate_hz: float, options: AllanOptions = ...) -> AllanDeviation:
    """Overlapping Allan deviation of y (N,) sampled at rate_hz [Hz]."""

def allan_deviation_per_axis(samples: ArrayLike, rate_hz: float, options: AllanOptions = ...) -> List[AllanDeviation]:
    """allan_deviation of each column of an (N,3) array; a list of three results."""

def analyse_tremor(recording: Any, *, cycles: List[Tuple[float, float]] = ..., hands: str = ..., state_radius_mm: float = ..., band: Tuple[float, float] = ..., rate_hz: float = ..., bootstrap: int = ..., voluntary: str = ...) -> Dict[str, Any]:
    """
    The tremor analysis of a phone recording of Paper IV's task, as `mova tremor`.

    cycles: [(start_s, end_s), …] or [] to find them at the rests; hands: 'right', 'left',
    'right,left' (blocks) or one per cycle; state_radius_mm: ring width r (8.20); band: the
    spectral tremor band [Hz]; rate_hz: resample onto it (0: only irregular recordings);
    voluntary: 'butterworth' (zero-phase 2 Hz low-pass, the default) or 'savgol' (the thesis').
    Returns a dict: spectral, rate_hz, resampled_hz, cycles, time_domain, all (pooled
    severity: d_mean_mm, d_std_mm, d_95_mm, their *_ci, invariant_distribution,
    frequency_hz, …), hands {'right': …, 'left': …}, signals (per analysed cycle, held
    samples: t_s, p_t2d [m], amplitude_m, amplitude_rms_m, voluntary_velocity), warnings
    ([{code, message}]), parts (contiguous parts between time gaps), postural (a phone held
    with no cycle: amplitude_mm, rms_3d_mm, frequency_hz over the recording and windows
    [{t_start_s, t_end_s, amplitude_mm, rms_3d_mm, frequency_hz, axis_n}]; not the thesis'
    d_mean; None otherwise), report. Without a gyroscope only the spectra are computed
    (time_domain False, postural None).
    """

def angle_between(q1: ArrayLike, q2: ArrayLike) -> float:
    """Angle [rad] of the rotation between q1 and q2, sign-independent."""

def apply_calibration(acc: ArrayLike, D: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Calibrated accelerometer D^-1 (y - b), (5.4), one sample per row [m/s²]."""

def axis_statistics(samples: ArrayLike, begin: int = ..., end: Optional[int] = ...) -> AxisStatistics:
    """Sample mean, unbiased variance and diagonal Sigma of rows [begin, end) of an (N,3) array."""

def band_power(f: ArrayLike, psd: ArrayLike, f_lo: float, f_hi: float) -> float:
    """Thesis (8.1): numpy.trapz of psd over f_lo <= f <= f_hi."""

def butterworth(order: int, cutoff_hz: float, fs_hz: float, highpass: bool = ...) -> NDArray[np.float64]:
    """Butterworth low-/high-pass in second-order sections (n_sections x 6, rows [b0 b1 b2 a0 a1 a2]); as scipy.signal.butter(order, cutoff_hz, btype, fs=fs_hz, output='sos')."""

def calibrate_accelerometer(recording: Any, gravity_m_s2: float = ..., stationary: Optional[Tuple[float, float]] = ..., samples: str = ..., fd: bool = ..., from_identity: bool = ..., gyr_midpoint: bool = ..., gyr_scale_uncertainty: float = ..., max_iterations: int = ...) -> Dict[str, Any]:
    """
    Accelerometer calibration through the EKF (Paper I): a dict with D, b, gyro_bias,
    Sigma_acc, Sigma_gyr, covariance, iterations, cost, converged, static_norm_rms_error
    (the names of `mova calibrate --json`), and status: 'ok', 'not-converged' or
    'ill-conditioned' (then D, b are only the starting point) or 'inconsistent'; message says
    why.
    stationary=(t0, t1) gives the initial rest [s]; samples: 'auto', 'all', 'still'.
    """

def central_difference(x: ArrayLike, dt: float) -> NDArray[np.float64]:
    """Thesis (6.8) symmetric difference, one-sided at the ends."""

def check_gyroscope_unit(recording: Any, imu: int = ...) -> Dict[str, Any]:
    """Whether the gyroscope's unit agrees with the turns the accelerometer (gravity) and an undisturbed magnetometer (the field) show: verdict, scale (the factor the stored gyroscope needs; ~57.3 for rad/s read as deg/s), intervals, field_intervals (those the magnetometer constrained too), total_rotation_deg, residual_deg, residual_unscaled_deg, reason."""

def check_plausibility(recording: Any) -> List[Dict[str, Any]]:
    """Plausibility warnings of a recording (gyroscope unit, accelerometer norm at rest, gyroscope bias): a list of dicts code, message, option, value."""

def crop(recording: Any, from_s: float, to_s: float) -> _Recording:
    """The samples with from_s <= t <= to_s [s] (sensor streams too)."""

def cross_matrix(v: ArrayLike) -> NDArray[np.float64]:
    """[v×], so that [v×] u = v × u."""

def csd(x: ArrayLike, y: ArrayLike, fs: float, window: str = ..., nperseg: int = ..., overlap: float = ..., nfft: int = ..., detrend: str = ..., signal_detrend: str = ..., scaling: str = ...) -> Tuple[NDArray[np.float64], NDArray[Any]]:
    """Welch cross spectral density (f [Hz], S_xy = E[conj(X)Y])."""

def cumulative_trapezoid(x: ArrayLike, dt: float) -> NDArray[np.float64]:
    """As scipy.integrate.cumulative_trapezoid(x, dx=dt, initial=0, axis=0)."""

def default_resample_rate_hz(t_s: ArrayLike) -> float:
    """The median rate of the time stamps t_s [s] (at least 2, strictly increasing), rounded to 1 Hz."""

def design_multisine(f_min_hz: float = ..., f_max_hz: float = ..., frequencies: int = ..., amplitude: float = ..., period_s: float = ..., channels: int = ..., invert_after_periods: int = ..., seed: int = ...) -> Dict[str, Any]:
    """Log-spaced multisine on the harmonics of 1/period with random phases (thesis 7.3/7.4): dict(f_hz, phase_rad (K x channels), amplitude, period_s, invert_after_periods)."""

def detect_stationary(t_s: ArrayLike, acc: Optional[ArrayLike] = ..., gyr: Optional[ArrayLike] = ..., options: StationaryOptions = ...) -> StationaryResult:
    """Stationary segments from t_s (N,) [s], acc (N,3) [m/s^2] and/or gyr (N,3) [rad/s]."""

def detrend(x: ArrayLike, type: str = ..., bp: List[int] = ...) -> NDArray[np.float64]:
    """Remove a constant or (piecewise) linear trend; as scipy.signal.detrend (axis 0)."""

def dominant_frequency(f: ArrayLike, psd: ArrayLike, f_lo: float, f_hi: float) -> float:
    """Thesis (8.2): argmax of psd over f_lo <= f <= f_hi."""

def double_integrate(acc: ArrayLike, dt: float) -> Tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Thesis (8.5)-(8.6): (velocity, position) from acceleration, both zero at sample 0."""

def double_pendulum_model(mass_kg: float = ..., height_m: float = ..., sample_time_s: float = ...) -> Dict[str, Any]:
    """Winter's segments and the upright linearisation (2.25)-(2.30) of the inverted double pendulum: dict(A, B, M, legs, trunk[, F, G] when sample_time_s > 0)."""

def drop_incomplete_samples(recording: Any) -> _Recording:
    """Leave out the samples in which a sensor is NaN (inside a gap of its own stream)."""

def estimate_balance_torque(recording: Any, smoothing: float = ..., window: int = ..., overlap: int = ..., acc_variance: float = ..., mass_kg: float = ..., height_m: float = ...) -> Dict[str, Any]:
    """States from the two IMUs and joint torques (as mova torque): dict(states N×4, torque N×2, input, F, G, sample_time_s)."""

def estimate_frf(d: ArrayLike, T: ArrayLike, phi: ArrayLike, fs_hz: float, f_hz: ArrayLike, segment_samples: int, skip_s: float = ...) -> Dict[str, Any]:
    """Joint input-output FRF (thesis 2.44) of the controller T = -H phi from the disturbance d: Welch csd with a boxcar window of segment_samples, no overlap, nfft = segment; dict(f_hz (K), H (K x n x n complex), condition (of S_dphi), segments)."""

def estimate_joint_centre(recording: Any, method: str = ..., threshold_rad_s: float = ..., starts: int = ..., seed: int = ...) -> Dict[str, Any]:
    """
    Joint centre of two IMUs on two links (Paper II): r1, r2 [m] from the joint centre to each
    sensor in its own frame (the joint is at -r_i), with the excitation of the motion.
    recording needs imus = [sensor 1, sensor 2] (read_recording of acc1_/gyr1_/acc2_/gyr2_).
    """

def estimate_orientation(recording: Any, *, frame: str = ..., magnetometer: Optional[str] = ..., smooth: bool = ..., thesis: bool = ..., imu: int = ..., params: Dict[str, str] = ...) -> Dict[str, Any]:
    """
    Orientation of every sample (EKF with orientation-deviation states, thesis 3.2).

    recording: what read_recording returns (or any object with t_s, acc, gyr, mag).
    frame: 'enu', 'nwu', 'ned'. magnetometer: 'heading' (the default's), 'vector' (the
    thesis'), 'initial-heading' (Paper II), 'none' (6D); None keeps the preset's. smooth: RTS smoother (offline).
    thesis: the plain filter of thesis 3.2. params: {name: value} tuning options, as the
    CLI's --param. Returns a dict: t_s, q_ns (N×4 [w x y z], sensor → navigation frame),
    gyr_bias (N×3 rad/s), orientation_std_rad (N×3), flags (dict of boolean arrays),
    init_q_ns, init_gyr_bias, init_rest_s, magnetometer, smoothed, warnings, report.
    """

def estimate_torque(F: ArrayLike, G: ArrayLike, y: ArrayLike, d: ArrayLike, smoothing: float = ..., window: int = ..., overlap: int = ...) -> Dict[str, Any]:
    """Inverse dynamics (7.14)-(7.15): dict(input=u_hat, torque=u_hat - d, ...)."""

def euler_from_quat(q: ArrayLike) -> NDArray[np.float64]:
    """[φx, φy, φz] [rad] of the thesis' z-y-x sequence; φz = 0 at gimbal lock."""

def exp_q(v: ArrayLike) -> NDArray[np.float64]:
    """exp_q(v) = [cos|v|, sin|v| v/|v|]; the rotation by θ about n is exp_q(θ/2 n)."""

def gradient(x: ArrayLike, dt: float, edge_order: int = ...) -> NDArray[np.float64]:
    """Numerical derivative on a uniform grid [unit/s]; as numpy.gradient(x, dt, axis=0)."""

def gradient_nonuniform(x: ArrayLike, t: ArrayLike, edge_order: int = ...) -> NDArray[np.float64]:
    """Numerical derivative at sample times t [s]; as numpy.gradient(x, t)."""

def gyroscope_bias(gyr: ArrayLike, begin: int, end: int) -> AxisStatistics:
    """Gyroscope bias (3.30): sample mean of gyr [rad/s] over the stationary rows [begin, end)."""

def identify(train: List[Tuple[Any, Any]], na: int, nb: int, nk: int = ..., basis: str = ..., M: int = ..., latent_lags: int = ..., domain_scale: float = ..., sweeps: int = ..., intercept: bool = ..., initial_covariance: float = ...) -> IdentifiedModel:
    """Trains y(t) = Theta phi(t) + Z gamma(t) by recursive LAVA over the records [(input, output), ...] (1-D arrays or N x channels). basis: 'laplace', 'fourier' or 'none' (ARX)."""

def log_q(q: ArrayLike) -> NDArray[np.float64]:
    """Inverse of exp_q: the shortest v (|v| <= pi/2) with exp_q(v) = ±q."""

def lowpass_noise(samples: int, channels: int, sample_time_s: float, variance: float = ..., time_constant_s: float = ..., gain: float = ..., seed: int = ...) -> NDArray[np.float64]:
    """White Gaussian noise through gain/(tau s + 1), discretised exactly (thesis 7.3): samples x channels, starting at 0."""

def make_window(window: str, n: int) -> NDArray[np.float64]:
    """The segment window of the given name and length."""

def model_from_json(json: Any) -> IdentifiedModel:
    """The inverse of IdentifiedModel.to_json() (a dict or a JSON string)."""

def moving_std(x: ArrayLike, window_samples: int) -> NDArray[np.float64]:
    """Centred moving (unbiased) standard deviation of x (N,), odd window >= 3."""

def multisine_sample(design: Dict[str, Any], t: ArrayLike) -> NDArray[np.float64]:
    """The multisine of design_multisine() at the times t [s]: N x channels (channels 2... change sign from invert_after_periods periods on)."""

def orientation_errors(q_est: ArrayLike, q_ref: ArrayLike, mask: List[bool] = ...) -> Dict[str, Any]:
    """
    BROAD's metric: RMSE [deg] of the total, heading (about z) and inclination angles of
    q_est ⊙ q_ref* over the rows where mask is true (all when empty) and q_ref is finite.
    """

def predict(model: IdentifiedModel, input: Any, output: Any, init: int) -> ModelResponse:
    """One-step-ahead prediction from the measured data."""

def quat_conj(q: ArrayLike) -> NDArray[np.float64]:
    """Conjugate [w, -x, -y, -z]."""

def quat_from_euler(euler_rad: ArrayLike) -> NDArray[np.float64]:
    """q = qx(φx) ⊙ qy(φy) ⊙ qz(φz), R = Rx Ry Rz (thesis (3.2)-(3.3), z-y-x sequence; SciPy 'XYZ')."""

def quat_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion (w >= 0) of a rotation matrix (Shepperd)."""

def quat_from_rotvec(rotvec: ArrayLike) -> NDArray[np.float64]:
    """exp_q(rotvec / 2)."""

def quat_mul(p: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Hamilton product p ⊙ q."""

def quat_normalize(q: ArrayLike) -> NDArray[np.float64]:
    """q / |q|."""

def read_recording(path: Union[str, os.PathLike[str]], **kwargs: Any) -> _Recording:
    """
    Read a .csv/.csv.gz file or a phyphox / Sensor Logger export folder.

    Options (keywords): rename (dict), acc_unit, gyr_unit, mag_unit, rate_hz [Hz],
    resample (onto t0 + k / rate_hz, or the median rate rounded to 1 Hz), allow_gaps,
    max_gap_periods, delimiter, decimal_comma, max_decompressed_bytes (default 2 GiB),
    max_cell_bytes (default 1 MiB), from_s and to_s [s] (keep from_s <= t <= to_s),
    accept_linear_acceleration.
    Returns a namespace: t_s (N,) [s]; acc, gyr, mag (N, 3) of the first IMU in m/s², rad/s,
    µT (or None); imus (list, one per sensor, with *_unit); extra (dict name -> (N,));
    nominal_rate_hz, resampled, source, format, notes; time_from_file (False when the file
    has no time column and t_s was made from rate_hz). Raises mova.Error on bad input.
    """

def resample(recording: Any, rate_hz: float) -> _Recording:
    """Linear interpolation of all channels and extra columns onto t0 + k / rate_hz."""

def rotation_matrix(q: ArrayLike) -> NDArray[np.float64]:
    """R(q) of thesis (3.4): for q_ns it maps sensor-frame vectors to the navigation frame."""

def rotvec_from_quat(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation vector θ n [rad], θ in [0, pi]."""

def savgol_filter(x: ArrayLike, window_length: int, polyorder: int, deriv: int = ..., delta: float = ..., mode: str = ...) -> NDArray[np.float64]:
    """As scipy.signal.savgol_filter(x, window_length, polyorder, deriv, delta, axis=0, mode)."""

def scenario_names() -> List[Tuple[str, str]]:
    """List of (name, description) of the simulator's scenarios."""

def shortest_arc(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Shortest rotation q with R(q) a = b (a, b normalised)."""

def sigmoid_nonlinearity(phi_rad: ArrayLike, gain: float = ..., flatness: float = ..., threshold_rad: float = ...) -> NDArray[np.float64]:
    """Paper III's input nonlinearity (7.11)-(7.12), element-wise."""

@overload
def simulate(scenario: str, *, seed: int = ..., rate_hz: float = ..., duration_s: float = ..., frame: str = ..., ideal_sensor: bool = ...) -> Dict[str, Any]:
    """Simulate a scenario (see scenario_names()). Returns a dict of arrays: t [s] (N), acc [m/s²], gyr [rad/s], mag [µT] (N×3, measured), true_q (N×4 [w x y z], q_ns), true_gyr, true_acc (specific force), true_mag, position [m], velocity [m/s], acc_bias, gyr_bias, mag_bias (N×3, the bias b of each sample), mag_disturbed (N, 1 where a magnetic disturbance is present), and the constants acc_gain, gyr_gain, mag_gain (3×3 D, so that y = D x + b + noise per sample, e.g. acc = true_acc @ acc_gain.T + acc_bias + e), g_up_n, m_n, *_noise_std, rate_hz, frame, and extra_truth (dict of the scenario's own truth columns, e.g. phone-to-ear's true_tremor_x_m, held, cycle, hand)."""
@overload
def simulate(model: IdentifiedModel, input: Any, output: Any, init: int) -> ModelResponse:
    """Free-run simulation (7.6)-(7.7): the first init outputs are the measured ones, then the model's own outputs are fed back."""

def simulate_balance(seed: int = ..., nonlinear: bool = ..., duration_s: float = ..., amplitude_Nm: float = ..., nonlinear_plant: bool = ...) -> _Recording:
    """Paper III's balance experiment (7.3) as a recording: imus[0] legs, imus[1] trunk, extra phi1_rad … d2_Nm (as mova simulate balance writes)."""

def simulate_phone_task(*, seed: int = ..., cycles_per_hand: int = ..., hand_order: List[str] = ..., right: Any = ..., left: Any = ..., cycle_min_s: float = ..., cycle_max_s: float = ..., rest_s: float = ..., rate_hz: float = ..., frame: str = ..., ideal_sensor: bool = ..., with_mag: bool = ..., noise_seed: int = ..., calibrated_acc: bool = ...) -> Dict[str, Any]:
    """Paper IV's task (phone lifted to the ear and back, cycles_per_hand per hand in hand_order) with a known tremor. right/left: dicts overriding amplitude_min_mm, amplitude_max_mm, frequency_hz, frequency_drift_hz, rotation_deg (defaults 1-4 mm, 5.5±0.5 Hz, 1° right; 1.5-5 mm, 6±0.5 Hz, 1.5° left). seed: the task; noise_seed: the sensor noise. calibrated_acc: no accelerometer bias or gain error (as after Paper I's calibration), the noise kept. Returns simulate()'s dict plus cycles (n×2 [s] lift-off, put-down), hands (list of 'right'/'left'), tremor_n (N×3 [m], nav frame), voluntary_velocity_n (N×3 [m/s]), tremor_frequency_hz, tremor_envelope_m, projected_amplitude_m (|tremor| in the plane ⟂ voluntary velocity), held, cycle (0 or 1..n), hand (0, 1 right, 2 left), all N."""

def simulate_servo(seed: int = ..., nonlinear: bool = ...) -> _Recording:
    """Paper III's position servo (7.4) as a recording with phi_rad, dphi_rad_s, u_V, d_V, r_rad."""

def solve_care(A: ArrayLike, B: ArrayLike, Q: ArrayLike, R: ArrayLike) -> Dict[str, Any]:
    """Stabilising solution of A^T P + P A - P B R^-1 B^T P + Q = 0 (thesis 2.41) by the Hamiltonian Schur method: dict(P, K = R^-1 B^T P, residual, closed_loop_abscissa); P as scipy.linalg.solve_continuous_are(A, B, Q, R)."""

def sosfiltfilt(sos: ArrayLike, x: ArrayLike) -> NDArray[np.float64]:
    """Zero-phase forward-backward filtering of x (1-D, or N x k column-wise); as scipy.signal.sosfiltfilt(sos, x, axis=0) with its defaults (odd padding)."""

def spectral_abscissa(A: ArrayLike) -> float:
    """Largest real part of the eigenvalues of A (< 0: stable)."""

def spectral_radius(F: ArrayLike) -> float:
    """Largest modulus of the eigenvalues of F (< 1: stable)."""

def split(recording: Any, at_gaps: bool = ..., every_s: float = ..., min_samples: int = ...) -> List[_Recording]:
    """
    Contiguous pieces of a recording: cut at every gap of any sensor (samples inside a
    sensor's gap left out) and/or every every_s seconds; a list of recordings.
    """

def timing_report(recording: Any, gap_periods: float = ...) -> Dict[str, Any]:
    """
    Timing of the recording's common time stamps and of each sensor stream (phone exports):
    rate, regularity and gaps (steps longer than gap_periods median periods), as a dict.
    """

def trapezoid(y: ArrayLike, x: ArrayLike) -> float:
    """As numpy.trapz(y, x)."""

def tremor_displacement(acc_n: ArrayLike, rate_hz: float, *, band: Tuple[float, float] = ..., band_order: int = ..., drift_cutoff_hz: float = ..., drift_order: int = ...) -> NDArray[np.float64]:
    """
    The held phone's tremor displacement [m] (N×3) from navigation-frame acceleration with
    gravity removed (acc_n, N×3 m/s², one contiguous regular part): linear detrend,
    zero-phase Butterworth band-pass (band_order high-pass and low-pass sections), then twice
    cumulative trapezoid, linear detrend and a zero-phase drift high-pass.
    """

def tremor_spectra(acc: ArrayLike, rate_hz: float, *, gyr: Optional[ArrayLike] = ..., band: Tuple[float, float] = ...) -> Dict[str, Any]:
    """
    Welch PSD of each axis with the thesis' settings (symmetric Hamming window of 2 s, 50 %
    overlap, nfft = max(256, next power of two), whole-signal linear detrend), the tremor
    power (trapezoid over the band, (8.1)) and the dominant frequency (8.2). acc: N×3 m/s²,
    gyr: N×3 rad/s, regularly sampled at rate_hz. Returns {'acc_x': {f_hz, psd, power,
    dominant_frequency_hz, unit}, …}.
    """

def welch(x: ArrayLike, fs: float, window: str = ..., nperseg: int = ..., overlap: float = ..., nfft: int = ..., detrend: str = ..., signal_detrend: str = ..., scaling: str = ...) -> Tuple[NDArray[np.float64], NDArray[Any]]:
    """Welch PSD (f [Hz], P); defaults are MATLAB pwelch's (docs/tremor.md)."""

def write_recording_csv(path: Union[str, os.PathLike[str]], recording: Any) -> None:
    """
    Write a recording (as returned by read_recording, or any object with t_s and acc/gyr/mag
    arrays and an optional extra dict) as CSV, atomically; read_recording reads it back exactly.
    """

def zero_order_hold(A: ArrayLike, B: ArrayLike, Ts: float) -> Tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Zero-order-hold discretisation (F, G) of dx/dt = A x + B u with step Ts [s]; as scipy.signal.cont2discrete((A, B, C, D), Ts, method='zoh')[:2]."""


# --- Streaming orientation filter (issue 19, plan §2; python/bind_ekf.cpp) -----------------

class OrientationOptions:
    """Settings of the orientation EKF (C++ mova::orientation::OrientationOptions).

    Every C++ member is an attribute and a keyword of the constructor; an unknown keyword is a
    mova.Error naming the valid ones. Units are in the names (_s, _rad_s, _m_s2, _uT, _deg).
    """

    frame: str
    """Navigation frame of q_ns: 'enu' (x east, y north, z up), 'nwu' or 'ned'."""
    magnetometer: str
    """'heading' (default), 'vector' (the thesis'), 'initial-heading' (Paper II) or 'none' (6D)."""
    initial_pose: str
    """Batch initialisation of estimate_orientation (the streaming filter uses initialize())."""
    gravity_m_s2: float
    init_rest_max_start_s: float
    init_fallback_window_s: float
    restart_after_gap_s: float
    stationary: StationaryOptions
    gyr_noise_density_rad_s_sqrt_hz: float
    gyr_scale_uncertainty: float
    gyr_midpoint: bool
    estimate_bias: bool
    bias_initial_std_rad_s: float
    bias_random_walk_rad_s_sqrt_s: float
    acc_gate_rel: float
    acc_lowpass_tau_s: float
    acc_noise_density_m_s2_sqrt_hz: float
    rest_detection: bool
    rest_gyr_deviation_max_rad_s: float
    rest_gyr_max_rad_s: float
    rest_acc_deviation_max_m_s2: float
    rest_min_duration_s: float
    rest_filter_tau_s: float
    rest_gyr_noise_floor_rad_s: float
    mag_heading_noise_density_rad_sqrt_hz: float
    mag_noise_density_uT_sqrt_hz: float
    mag_rejection: bool
    mag_norm_tolerance_rel: float
    mag_dip_tolerance_deg: float
    mag_min_undisturbed_s: float
    mag_new_reference_s: float
    mag_new_reference_min_rate_rad_s: float
    smooth: bool
    def __init__(self, **kwargs: Any) -> None:
        """Defaults, then each keyword set as the attribute of the same name."""
    @staticmethod
    def thesis(**kwargs: Any) -> OrientationOptions:
        """The plain filter of thesis 3.2, then the keywords."""
    def validate(self) -> None:
        """Raise mova.Error naming the first setting out of range."""
    def to_dict(self) -> Dict[str, Any]:
        """Every setting by name (enums as their names), as the CLI's JSON prints them."""

class EkfUpdateInfo:
    """What the last OrientationEkf.update() did (read-only)."""

    @property
    def gyr_valid(self) -> bool:
        """The time update was applied (False for a NaN gyroscope sample)."""
    @property
    def acc_used(self) -> bool:
        """The accelerometer update was applied (the gate passed)."""
    @property
    def mag_used(self) -> bool:
        """The magnetometer update was applied."""
    @property
    def mag_disturbed(self) -> bool:
        """The magnetometer sample was rejected as disturbed."""
    @property
    def at_rest(self) -> bool:
        """Rest was detected; the bias was updated from the gyroscope."""

class MagneticReference:
    """The magnetic field the filter compares the magnetometer with."""

    @property
    def field_n(self) -> NDArray[np.float64]:
        """(3,) [µT] m_n in the navigation frame; zero when unknown."""
    @property
    def norm_uT(self) -> float:
        """[µT] |m_n|."""
    @property
    def dip_rad(self) -> float:
        """[rad] angle of m_n below the horizontal."""
    @property
    def valid(self) -> bool:
        """A reference is known (norm_uT > 0)."""

class OrientationEkf:
    """Streaming orientation EKF (thesis 3.2): one update() per sample, or update_batch().

    q_ns is [w x y z] and maps sensor-frame vectors to the navigation frame of options.frame.
    A filter pickles, copies and deep-copies with its options and state; a continuation from a
    restored state is the same, bit for bit, as running straight through.
    """

    class State:
        """Everything update() reads and writes between samples (copy it with state())."""

        @property
        def q_ns(self) -> NDArray[np.float64]:
            """(4,) [w x y z] orientation."""
        @property
        def gyr_bias(self) -> NDArray[np.float64]:
            """(3,) [rad/s] gyroscope-bias estimate."""
        @property
        def covariance(self) -> NDArray[np.float64]:
            """(6, 6) covariance of [η; δb] [rad², rad²/s², rad²/s]."""
        @property
        def mag_reference(self) -> MagneticReference:
            """The magnetic reference in use."""
        def to_dict(self) -> Dict[str, Any]:
            """Every member by name (the JSON of the library's ekf_json, version 1)."""

    def __init__(self, options: Optional[OrientationOptions] = ..., **kwargs: Any) -> None:
        """A filter, level and uncertain until initialize(); kwargs set options' members."""
    def initialize(
        self,
        q_ns: ArrayLike,
        gyr_bias: ArrayLike = ...,
        covariance: Optional[ArrayLike] = ...,
        mag_reference: Optional[MagneticReference] = ...,
    ) -> None:
        """Start from q_ns [w x y z] (normalised), gyr_bias (3,) [rad/s], a 6×6 covariance."""
    def update(
        self, gyr: ArrayLike, acc: ArrayLike, dt: float, mag: Optional[ArrayLike] = ...
    ) -> None:
        """One sample: gyr (3,) [rad/s], acc (3,) [m/s²] specific force, dt [s] ≥ 0 since the
        previous sample (0 for the first), mag (3,) [µT] or None; all in the sensor frame."""
    def update_batch(
        self,
        gyr: ArrayLike,
        acc: ArrayLike,
        dt: Union[float, ArrayLike],
        mag: Optional[ArrayLike] = ...,
    ) -> NDArray[np.float64]:
        """update() for each row of gyr, acc (and mag), (N, 3) each, in C++ without the GIL;
        dt [s] a float or (N,). Returns q_ns after each sample, (N, 4) [w x y z]."""
    @property
    def q_ns(self) -> NDArray[np.float64]:
        """(4,) [w x y z] current orientation, sensor → navigation frame."""
    @property
    def gyr_bias(self) -> NDArray[np.float64]:
        """(3,) [rad/s] current gyroscope-bias estimate."""
    @property
    def covariance(self) -> NDArray[np.float64]:
        """(6, 6) covariance of [η; δb] (η in the navigation frame)."""
    @property
    def last(self) -> EkfUpdateInfo:
        """What the last update did."""
    @property
    def mag_reference(self) -> MagneticReference:
        """The magnetic reference in use."""
    @property
    def options(self) -> OrientationOptions:
        """A copy of the settings."""
    def state(self) -> OrientationEkf.State:
        """A copy of the filter's state (a checkpoint)."""
    def set_state(self, state: OrientationEkf.State) -> None:
        """Continue from a state (of a filter with the same options)."""
