#pragma once
// Physical and numerical settings of the fluid solver (filled from the scene's [fluid] table).
namespace fsi::fluid {

enum class Diffusion { Explicit, Implicit };
enum class Forcing { None, FlowRate, PressureGradient };

struct FluidSettings {
  double nu = 1e-3;     // kinematic viscosity, m²/s
  double rho = 1000.0;  // density, kg/m³
  Diffusion diffusion = Diffusion::Explicit;
  Forcing forcing = Forcing::None;
  int flow_dir = 0;              // direction of the bulk flow / forcing (0 = x)
  double bulk_velocity = 0.0;    // m/s, target of constant flow rate
  double pressure_gradient = 0.0;  // Pa/m, imposed −dp/dx > 0 drives flow in +x
};

}  // namespace fsi::fluid
