// Paper III for Python: the pendulum model, the closed-loop balance and servo simulators, and
// torque estimation by inverse dynamics, with the names of the CLI's files.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "mova/balance/neuromuscular.hpp"
#include "mova/balance/torque.hpp"
#include "mova/balance/torque_json.hpp"
#include "mova/biomech/pendulum.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/servo.hpp"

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

  m.def(
      "simulate_balance",
      [](std::uint64_t seed, bool nonlinear, double duration_s, double amplitude_Nm,
         bool nonlinear_plant) {
        sim::BalanceOptions o;
        o.seed = seed;
        o.controller.nonlinear = nonlinear;
        o.duration_s = duration_s;
        o.disturbance.amplitude = amplitude_Nm;
        o.linear_plant = !nonlinear_plant;
        Recording rec;
        {
          py::gil_scoped_release release;
          rec = sim::balance_recording(sim::simulate_balance(o), o);
        }
        return to_namespace(rec);
      },
      py::arg("seed") = 1, py::arg("nonlinear") = false, py::arg("duration_s") = 80.0,
      py::arg("amplitude_Nm") = 10.0, py::arg("nonlinear_plant") = false,
      "Paper III's balance experiment (7.3) as a recording: imus[0] legs, imus[1] trunk, extra "
      "phi1_rad … d2_Nm (as mova simulate balance writes).");

  m.def(
      "simulate_servo",
      [](std::uint64_t seed, bool nonlinear) {
        sim::ServoOptions o;
        o.seed = seed;
        o.nonlinear = nonlinear;
        return to_namespace(sim::servo_recording(sim::simulate_servo(o)));
      },
      py::arg("seed") = 1, py::arg("nonlinear") = false,
      "Paper III's position servo (7.4) as a recording with phi_rad, dphi_rad_s, u_V, d_V, r_rad.");

  m.def(
      "estimate_torque",
      [](const Eigen::MatrixXd& F, const Eigen::MatrixXd& G, const Eigen::MatrixXd& y,
         const Eigen::MatrixXd& d, double smoothing, Eigen::Index window, Eigen::Index overlap) {
        const sysid::TorqueEstimate e =
            sysid::estimate_torque({F, G, 0.0}, y, d, {smoothing, window, overlap});
        py::dict out;
        out["input"] = e.input;
        out["torque"] = e.torque;
        out["windows"] = e.windows;
        out["model_residual_rms"] = e.model_residual_rms;
        return out;
      },
      py::arg("F"), py::arg("G"), py::arg("y"), py::arg("d"), py::arg("smoothing") = 1e-4,
      py::arg("window") = 0, py::arg("overlap") = 50,
      "Inverse dynamics (7.14)-(7.15): dict(input=u_hat, torque=u_hat - d, ...).");

  m.def(
      "estimate_balance_torque",
      [](const py::object& recording, double smoothing, Eigen::Index window, Eigen::Index overlap,
         double acc_variance, double mass_kg, double height_m) {
        balance::BalanceTorqueOptions o;
        o.body = biomech::winter_double_pendulum(mass_kg, height_m);
        o.solver = {smoothing, window, overlap};
        o.acc_noise_variance_m2_s4 = acc_variance;
        const Recording rec = from_object(recording);
        balance::BalanceTorqueResult r;
        {
          py::gil_scoped_release release;
          r = balance::estimate_balance_torque(rec, o);
        }
        py::dict out;
        out["states"] = r.states;
        out["torque"] = r.estimate.torque;
        out["input"] = r.estimate.input;
        out["F"] = r.model.F;
        out["G"] = r.model.G;
        // F, G stay NumPy; the scalar shared with mova torque --json comes from its writer.
        out["sample_time_s"] = to_python(balance::to_json(r).at("sample_time_s"));
        return out;
      },
      py::arg("recording"), py::arg("smoothing") = 1e-4, py::arg("window") = 0,
      py::arg("overlap") = 50, py::arg("acc_variance") = 4.0, py::arg("mass_kg") = 75.0,
      py::arg("height_m") = 1.80,
      "States from the two IMUs and joint torques (as mova torque): dict(states N×4, torque N×2, "
      "input, F, G, sample_time_s).");
}

}  // namespace mova::python
