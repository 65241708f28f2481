// Paper III for Python: the pendulum model, the closed-loop balance and servo simulators, and
// torque estimation by inverse dynamics, with the names of the CLI's files. The option structs
// TorqueEstimationOptions, BalanceTorqueOptions and ServoOptions are classes whose keywords are
// the C++ member names; estimate_balance_torque returns a mova._results.BalanceTorque (to_dict() =
// balance::to_json, the model keys of `mova torque --json`). The simulations and the estimates
// release the GIL.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "mova/balance/neuromuscular.hpp"
#include "mova/balance/torque.hpp"
#include "mova/balance/torque_json.hpp"
#include "mova/biomech/pendulum.hpp"
#include "mova/core/error.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/servo.hpp"
#include "options_binding.hpp"
#include "result.hpp"

namespace mova::python {

void bind_balance(pybind11::module_& m) {
  namespace py = pybind11;
  m.def(
      "double_pendulum_model",
      [](double mass_kg, double height_m, double sample_time_s) {
        const biomech::DoublePendulumParameters p =
            biomech::winter_double_pendulum(mass_kg, height_m);
        const biomech::DoublePendulum plant(p);
        const control::LinearSystem lin = plant.linearise();
        py::dict out;
        out["A"] = lin.A;
        out["B"] = lin.B;
        out["M"] = plant.mass_matrix(Eigen::Vector2d::Zero());
        if (sample_time_s > 0) {
          const control::DiscreteSystem d = control::zero_order_hold(lin, sample_time_s);
          out["F"] = d.F;
          out["G"] = d.G;
        }
        const auto segment = [](const biomech::Segment& s) {
          py::dict d;
          d["mass_kg"] = s.mass_kg;
          d["length_m"] = s.length_m;
          d["com_m"] = s.com_m;
          d["inertia_kg_m2"] = s.inertia_kg_m2;
          return d;
        };
        out["legs"] = segment(p.legs);
        out["trunk"] = segment(p.trunk);
        return out;
      },
      py::arg("mass_kg") = 75.0, py::arg("height_m") = 1.80, py::arg("sample_time_s") = 0.0,
      "Winter's segments and the upright linearisation (2.25)-(2.30) of the inverted double "
      "pendulum: dict(A, B, M, legs, trunk[, F, G] when sample_time_s > 0).");

  m.def(
      "sigmoid_nonlinearity",
      [](const Eigen::VectorXd& phi_rad, double gain, double flatness, double threshold_rad) {
        const balance::SigmoidNonlinearity g{gain, flatness, threshold_rad};
        g.validate();
        return Eigen::VectorXd(phi_rad.unaryExpr([&](double x) { return g(x); }));
      },
      py::arg("phi_rad"), py::arg("gain") = 1.2, py::arg("flatness") = 5.0,
      py::arg("threshold_rad") = 0.17453292519943295,
      "Paper III's input nonlinearity (7.11)-(7.12), element-wise.");

  using sim::BalanceOptions;
  OptionsClass<BalanceOptions>(m, "BalanceOptions",
                               "Paper III's balance experiment (7.3); the body (Winter's), the "
                               "controller, the disturbance multisine and the IMU mounts keep "
                               "their defaults")
      .field("linear_plant", &BalanceOptions::linear_plant,
             "integrate the linearised pendulum (2.25) as Paper III (else the nonlinear (2.19))")
      .field("duration_s", &BalanceOptions::duration_s, "[s] > 0 (7.3: 80 s)")
      .field("sample_time_s", &BalanceOptions::sample_time_s, "[s] Ts of the recording")
      .field("step_s", &BalanceOptions::step_s, "[s] RK4 step; must divide Ts")
      .field("max_delay_s", &BalanceOptions::max_delay_s, "[s] length of the delay line")
      .field("internal_noise_sample_time_s", &BalanceOptions::internal_noise_sample_time_s,
             "[s] the internal noise is drawn and held at this period")
      .field("acc_noise_variance_m2_s4", &BalanceOptions::acc_noise_variance_m2_s4,
             "[m²/s⁴] per-sample accelerometer noise variance")
      .field("gyr_noise_variance_rad2_s2", &BalanceOptions::gyr_noise_variance_rad2_s2,
             "[rad²/s²] per-sample gyroscope noise variance")
      .field("initial_phi_rad", &BalanceOptions::initial_phi_rad, "[rad] (2,) a lean at t = 0")
      .field("fall_angle_rad", &BalanceOptions::fall_angle_rad,
             "[rad] a segment beyond this has fallen: an error")
      .field("seed", &BalanceOptions::seed, "phases of the disturbance, noise")
      .finish()
      .def("validate", &BalanceOptions::validate);
  m.def(
      "simulate_balance",
      [](const py::object& options, const py::kwargs& kwargs) {
        // The keywords of before (and of mova simulate balance's flags) besides the members:
        // nonlinear (the controller's sigmoid input (7.11)), amplitude_Nm (of each disturbance
        // component) and nonlinear_plant (= not linear_plant).
        py::dict rest(kwargs);
        auto pop = [&rest](const char* name) {
          return rest.contains(name) ? py::object(rest.attr("pop")(name)) : py::object(py::none());
        };
        const py::object nonlinear = pop("nonlinear");
        const py::object amplitude_Nm = pop("amplitude_Nm");
        if (rest.contains("nonlinear_plant"))
          rest["linear_plant"] =
              !keyword_value<bool>(pop("nonlinear_plant"), "nonlinear_plant", "True or False");
        BalanceOptions o;
        try {
          o = options_from<BalanceOptions>(options, rest);
        } catch (const ConfigError& e) {
          throw ConfigError(std::string(e.what()) +
                            "; and nonlinear, amplitude_Nm, nonlinear_plant");
        }
        if (!nonlinear.is_none())
          o.controller.nonlinear = keyword_value<bool>(nonlinear, "nonlinear", "True or False");
        if (!amplitude_Nm.is_none())
          o.disturbance.amplitude =
              keyword_value<double>(amplitude_Nm, "amplitude_Nm", "a number [N m]");
        o.validate();
        Recording rec;
        {
          py::gil_scoped_release release;
          rec = sim::balance_recording(sim::simulate_balance(o), o);
        }
        return to_namespace(rec);
      },
      py::arg("options") = py::none(),
      "Paper III's balance experiment (7.3) as a recording: imus[0] legs, imus[1] trunk, extra "
      "phi1_rad … d2_Nm (as mova simulate balance writes). options: a BalanceOptions; keywords "
      "set its members (seed=1, duration_s=80, …) and, as before, nonlinear=False (the sigmoid "
      "input), amplitude_Nm=10, nonlinear_plant=False.");

  using sim::ServoOptions;
  OptionsClass<ServoOptions>(m, "ServoOptions",
                             "Paper III's position servo (7.4); the disturbance keeps its "
                             "multisine")
      .field("motor_gain_rad_s_V", &ServoOptions::motor_gain_rad_s_V,
             "[rad/(V s)] K, steady speed per volt")
      .field("motor_time_constant_s", &ServoOptions::motor_time_constant_s,
             "[s] mechanical time constant of motor + disk")
      .field("voltage_limit_V", &ServoOptions::voltage_limit_V, "[V] the motor's input range ±")
      .field("nonlinear", &ServoOptions::nonlinear, "apply the dead zone + saturation (7.19)")
      .field("dead_zone_V", &ServoOptions::dead_zone_V, "[V] u_min (7.19)")
      .field("saturation_V", &ServoOptions::saturation_V, "[V] u_max (7.19)")
      .field("sample_time_s", &ServoOptions::sample_time_s, "[s] controller and recording Ts")
      .field("step_s", &ServoOptions::step_s, "[s] RK4 step of the motor; must divide Ts")
      .field("samples", &ServoOptions::samples, "N (7.4.1)")
      .field("reference_rad", &ServoOptions::reference_rad, "[rad] constant reference r")
      .field("imu_radius_m", &ServoOptions::imu_radius_m, "[m] IMU distance from the axis")
      .field("acc_noise_variance_m2_s4", &ServoOptions::acc_noise_variance_m2_s4,
             "[m²/s⁴] per-sample accelerometer noise variance")
      .field("gyr_noise_variance_rad2_s2", &ServoOptions::gyr_noise_variance_rad2_s2,
             "[rad²/s²] per-sample gyroscope noise variance")
      .field("seed", &ServoOptions::seed, "phases of d and the IMU noise")
      .finish()
      .def("validate", &ServoOptions::validate);
  m.def(
      "simulate_servo",
      [](const py::object& options, const py::kwargs& kwargs) {
        const auto o = options_from<ServoOptions>(options, kwargs);
        o.validate();
        Recording rec;
        {
          py::gil_scoped_release release;
          rec = sim::servo_recording(sim::simulate_servo(o));
        }
        return to_namespace(rec);
      },
      py::arg("options") = py::none(),
      "Paper III's position servo (7.4) as a recording with phi_rad, dphi_rad_s, u_V, d_V, "
      "r_rad. options: a ServoOptions; keywords set its members (seed=1, nonlinear=False, …).");

  using sysid::TorqueEstimationOptions;
  OptionsClass<TorqueEstimationOptions>(m, "TorqueEstimationOptions",
                                        "The inverse-dynamics problem (7.14)")
      .field("smoothing", &TorqueEstimationOptions::smoothing, "λ of (7.14), >= 0")
      .field("window_samples", &TorqueEstimationOptions::window_samples,
             "0: one problem over the whole record; else the window length")
      .field("overlap_samples", &TorqueEstimationOptions::overlap_samples,
             "overlap of consecutive windows")
      .finish()
      .def("validate", &TorqueEstimationOptions::validate);
  m.def(
      "estimate_torque",
      [](const Eigen::MatrixXd& F, const Eigen::MatrixXd& G, const Eigen::MatrixXd& y,
         const Eigen::MatrixXd& d, const py::object& options, const py::kwargs& kwargs) {
        // As before: window and overlap name window_samples and overlap_samples.
        py::dict rest(kwargs);
        if (rest.contains("window")) rest["window_samples"] = rest.attr("pop")("window");
        if (rest.contains("overlap")) rest["overlap_samples"] = rest.attr("pop")("overlap");
        const auto o = options_from<TorqueEstimationOptions>(options, rest);
        o.validate();
        std::optional<sysid::TorqueEstimate> e;
        {
          py::gil_scoped_release release;
          e = sysid::estimate_torque({F, G, 0.0}, y, d, o);
        }
        py::dict out;
        out["input"] = e->input;
        out["torque"] = e->torque;
        out["windows"] = e->windows;
        out["model_residual_rms"] = e->model_residual_rms;
        return make_result("TorqueEstimate", out);
      },
      py::arg("F"), py::arg("G"), py::arg("y"), py::arg("d"), py::arg("options") = py::none(),
      "Inverse dynamics (7.14)-(7.15): a TorqueEstimate (input=u_hat, torque=u_hat - d, "
      "windows, model_residual_rms). options: a TorqueEstimationOptions; keywords smoothing, "
      "window_samples (or window), overlap_samples (or overlap).");

  using balance::BalanceTorqueOptions;
  OptionsClass<BalanceTorqueOptions>(m, "BalanceTorqueOptions",
                                     "Torque estimation from two IMUs (Paper III); the body is "
                                     "Winter's for mass_kg, height_m")
      .field("solver", &BalanceTorqueOptions::solver, "TorqueEstimationOptions (7.14)")
      .field("acc_noise_variance_m2_s4", &BalanceTorqueOptions::acc_noise_variance_m2_s4,
             "[m²/s⁴] per-sample accelerometer variance, for the EKF")
      .field("gyr_noise_variance_rad2_s2", &BalanceTorqueOptions::gyr_noise_variance_rad2_s2,
             "[rad²/s²] per-sample gyroscope variance, for the EKF")
      .finish();
  m.def(
      "estimate_balance_torque",
      [](const py::object& recording, const py::object& options, const py::kwargs& kwargs) {
        // The keywords of before (and of mova torque's flags) besides the members: smoothing,
        // window, overlap (the solver's), acc_variance, and the body's mass_kg, height_m.
        py::dict rest(kwargs);
        auto pop = [&rest](const char* name) {
          return rest.contains(name) ? py::object(rest.attr("pop")(name)) : py::object(py::none());
        };
        const py::object mass_kg = pop("mass_kg");
        const py::object height_m = pop("height_m");
        py::dict solver;
        for (const auto& [old_name, member] :
             {std::pair{"smoothing", "smoothing"}, std::pair{"window", "window_samples"},
              std::pair{"overlap", "overlap_samples"}}) {
          if (rest.contains(old_name)) solver[member] = pop(old_name);
        }
        if (rest.contains("acc_variance")) rest["acc_noise_variance_m2_s4"] = pop("acc_variance");
        BalanceTorqueOptions o;
        try {
          o = options_from<BalanceTorqueOptions>(options, rest);
        } catch (const ConfigError& e) {
          throw ConfigError(std::string(e.what()) +
                            "; and smoothing, window, overlap, acc_variance, mass_kg, height_m");
        }
        if (py::len(solver) > 0) {
          py::object s = py::cast(o.solver);
          set_options(s, solver);
          o.solver = s.cast<sysid::TorqueEstimationOptions>();
        }
        o.body = biomech::winter_double_pendulum(
            mass_kg.is_none() ? 75.0 : keyword_value<double>(mass_kg, "mass_kg", "a number [kg]"),
            height_m.is_none() ? 1.80
                               : keyword_value<double>(height_m, "height_m", "a number [m]"));
        o.solver.validate();
        const Recording rec = from_object(recording);
        std::optional<balance::BalanceTorqueResult> r;
        {
          py::gil_scoped_release release;
          r = balance::estimate_balance_torque(rec, o);
        }
        py::dict out;
        out["states"] = r->states;
        out["torque"] = r->estimate.torque;
        out["input"] = r->estimate.input;
        out["F"] = r->model.F;
        out["G"] = r->model.G;
        // F, G stay NumPy; the scalars shared with mova torque --json come from its writer.
        const nlohmann::json j = balance::to_json(*r);
        for (const char* key : {"sample_time_s", "windows", "model_residual_rms"})
          out[key] = to_python(j.at(key));
        return make_result("BalanceTorque", out, j);
      },
      py::arg("recording"), py::arg("options") = py::none(),
      "States from the two IMUs and joint torques (as mova torque): a BalanceTorque (states N×4 "
      "[rad, rad/s], torque N×2 [N m], input, F, G, sample_time_s [s], windows, "
      "model_residual_rms). options: a BalanceTorqueOptions; keywords set its members and, as "
      "before, smoothing=1e-4, window=0, overlap=50, acc_variance=4.0 [m²/s⁴], mass_kg=75, "
      "height_m=1.80. to_dict() is the model keys of `mova torque --json`.");
}

}  // namespace mova::python
