// fsi-coupler: parse, validate, bootstrap, hand over to the driver.
#include <cstdio>
#include <iostream>

#include "coupler/coupler_driver.hpp"
#include "fsi/bootstrap.hpp"
#include "fsi/error.hpp"
#include "fsi/exit_status.hpp"
#include "fsi/output.hpp"

int main(int argc, char** argv) {
  return fsi::run_program(argc, argv, [&](const fsi::ProgramArgs& args) {
    auto scene = fsi::config::Scene::load(args.scene, args.overrides);
    const auto plan = fsi::coupling::check_scene(scene);
    if (args.check) {
      if (!args.resolved_file.empty()) fsi::write_file_atomic(args.resolved_file, scene.to_toml());
      if (args.plan) std::cout << plan.json() << std::endl;
      return 0;
    }
    if (plan.standalone) throw fsi::UserError("scene has a single participant and no [coupling]: run it alone");
    fsi::MpiSession mpi(argc, argv);
    try {
      return fsi::coupling::run_coupler(scene, args);
    } catch (const fsi::PeerFailure& e) {
      fsi::exit_without_finalize(std::string("fsi-coupler: peer failure: ") + e.what(), fsi::exit_code(fsi::ExitStatus::DeadPeer));
    } catch (const fsi::BlowUpError& e) {
      fsi::exit_without_finalize(std::string("fsi-coupler: blow-up: ") + e.what(), fsi::exit_code(fsi::ExitStatus::BlowUp));
    } catch (const fsi::UserError& e) {
      fsi::exit_without_finalize(std::string("fsi-coupler: error: ") + e.what(), fsi::exit_code(fsi::ExitStatus::UserError));
    } catch (const std::exception& e) {
      fsi::exit_without_finalize(std::string("fsi-coupler: internal error: ") + e.what(),
                                 fsi::exit_code(fsi::ExitStatus::Internal));
    }
  });
}
