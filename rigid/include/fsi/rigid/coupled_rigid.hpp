#pragma once
// fsi-rigid as a coupled participant (fsi::CoupledSolver): sends the body's surface markers
// (position, velocity, normal, area; ids = surface point index) at the end of every window and
// integrates the tractions it receives into the force and torque on the body.
#include <memory>

#include "fsi/coupled_solver.hpp"
#include "fsi/rigid/rigid_body.hpp"

namespace fsi::rigid {

std::unique_ptr<CoupledSolver> make_coupled_rigid(RigidBody body, int rank, std::string name,
                                                  std::filesystem::path out_dir);

}  // namespace fsi::rigid
