// In-process participant around an OscillatorMass (unit tests).
#include "fsi/error.hpp"
#include "fsi/timer.hpp"
#include "oscillator/mass.hpp"

namespace fsi::oscillator {

OscillatorParticipant::OscillatorParticipant(const coupling::OscillatorParams& params, int which)
    : mass_(params, which) {}

std::string OscillatorParticipant::name() const {
  return mass_.which() == 1 ? "mass1" : "mass2";
}

void OscillatorParticipant::start_advance(const coupling::WindowRequest& request,
                                          const coupling::InterfaceData& in) {
  Stopwatch watch;
  watch.start();
  const char* wanted = mass_.which() == 1 ? OscillatorMass::force_field
                                          : OscillatorMass::position_field;
  std::optional<double> received;
  if (in.size() > 0) {
    const coupling::InterfaceField* f = in.find(wanted);
    if (f == nullptr || f->values.size() != 1)
      throw UserError(name() + ": expected one point with field '" + wanted + "'");
    received = f->values[0];
  }
  pending_ = mass_.advance(request, received);
  pending_time_ = request.t1;
  watch.stop();
  pending_result_ = {watch.seconds(), mass_.substeps_last(), 0.0};
}

coupling::WindowResult OscillatorParticipant::finish_advance(coupling::InterfaceData& out) {
  const char* field = mass_.which() == 1 ? OscillatorMass::position_field
                                         : OscillatorMass::force_field;
  if (out.size() != 1 || out.fields.size() != 1 || out.fields[0].name != field) {
    out = coupling::InterfaceData{};
    out.ids = {std::int64_t(mass_.which())};
    out.add_field(field, 1);
  }
  out.time = pending_time_;
  out.fields[0].values[0] = pending_;
  return pending_result_;
}

}  // namespace fsi::oscillator
