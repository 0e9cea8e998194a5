/// The small fluid case of the fluid restart tests (restart_fluid_*_test.cpp): a lid-driven
/// cavity [0, 1]^3 of 3^3 cubes refined once (216 elements, 756 faces, two levels), lid z = 1
/// moving with 1 m/s in x, Re = rho U L / mu = 200, convection on, the fractional-step theta
/// scheme at dt = 0.05 s (measured: about 10 ms per step), a force on the lid (both methods, with
/// coefficients) and a pressure probe, so that every column of fluid.csv depends on the whole
/// solver state (the volume-integral force also on the previous step's velocity). `time` is the
/// [fluid.time] body, `output` the [output] body.
#pragma once

#include <string>

namespace restart_fluid_test {

inline const std::string kFixedStep = "dt = 0.05";
/// Crank-Nicolson with a CFL limit that makes the steps vary (0.03 s and less).
inline const std::string kCfl = "dt = 0.05\nscheme = \"crank_nicolson\"\ncfl = 0.03";
/// The CFL steps with the linearisation about the extrapolated velocity, which reads the
/// previous step's start and size from the state (fluid::Linearisation::extrapolated).
inline const std::string kCflExtrapolated =
    kCfl + "\n\n[fluid.nonlinear]\nmethod = \"extrapolated\"";

inline std::string case_text(double t_end, const std::string& time = kFixedStep,
                             const std::string& output =
                                 "frame_interval = 0.1\n"
                                 "series_interval = 0.1") {
  return R"([run]
name = "lid_restart"
t_end = )" +
         std::to_string(t_end) +
         R"(

[output]
directory = "out"
)" + output +
         R"(

[mesh]
kind = "box"
cells = [3, 3, 3]
upper = [1, 1, 1]
side_names = ["wall", "wall", "wall", "wall", "wall", "lid"]
refinements = 1

[fluid]
density = 2.0
viscosity = 0.01

[fluid.time]
)" + time +
         R"(

[[fluid.boundary]]
part = "lid"
type = "moving_wall"
velocity = [1, 0, 0]

[[fluid.force]]
part = "lid"
reference_velocity = 0.5
reference_area = 2.0

[[fluid.probe]]
name = "centre"
position = [0.5, 0.5, 0.5]
)";
}

}  // namespace restart_fluid_test
