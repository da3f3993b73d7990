#include "coupler/peer_participant.hpp"

#include <algorithm>

#include "fsi/error.hpp"

namespace fsi::coupling {

std::vector<fsi::FieldSpec> parse_field_specs(const std::vector<std::string>& entries) {
  std::vector<fsi::FieldSpec> out;
  for (const auto& e : entries) {
    const auto colon = e.find(':');
    fsi::FieldSpec f{e.substr(0, colon), 1};
    if (colon != std::string::npos) {
      try {
        f.components = std::stoi(e.substr(colon + 1));
      } catch (...) {
        f.components = 0;
      }
    }
    if (f.name.empty() || f.components < 1)
      throw UserError("participant.sends entry '" + e + "' must be \"name\" or \"name:components\"");
    out.push_back(f);
  }
  return out;
}

PeerParticipant::PeerParticipant(fsi::PeerLink& link, std::vector<fsi::FieldSpec> sends)
    : link_(link), sends_(std::move(sends)) {
  command_.send_fields = sends_;
}

namespace {
bool same_fields(const InterfaceData& in, const fsi::InterfaceData& wire) {
  if (in.fields.size() != wire.fields().size()) return false;
  for (std::size_t i = 0; i < in.fields.size(); ++i)
    if (in.fields[i].name != wire.fields()[i].name || in.fields[i].components != wire.fields()[i].components)
      return false;
  return true;
}

// Copies into the wire representation; allocates only when the field list or point count grows.
void to_wire(const InterfaceData& in, fsi::InterfaceData& wire) {
  if (!same_fields(in, wire)) {
    std::vector<fsi::FieldSpec> specs;
    for (const auto& f : in.fields) specs.push_back({f.name, f.components});
    wire.set_fields(specs);
  }
  wire.resize(in.size());
  wire.time = in.time;
  std::copy(in.ids.begin(), in.ids.end(), wire.ids().begin());
  for (std::size_t i = 0; i < in.fields.size(); ++i)
    std::copy(in.fields[i].values.begin(), in.fields[i].values.end(), wire.field(i).begin());
}

void from_wire(const fsi::InterfaceData& wire, InterfaceData& out) {
  out.time = wire.time;
  out.ids.assign(wire.ids().begin(), wire.ids().end());
  out.fields.resize(wire.fields().size());
  for (std::size_t i = 0; i < wire.fields().size(); ++i) {
    auto& f = out.fields[i];
    f.name = wire.fields()[i].name;
    f.components = wire.fields()[i].components;
    const auto v = wire.field(i);
    f.values.assign(v.begin(), v.end());
  }
}
}  // namespace

void PeerParticipant::start_advance(const WindowRequest& request, const InterfaceData& in) {
  command_.window = std::uint64_t(request.window);
  command_.t0 = request.t0;
  command_.t1 = request.t1;
  command_.max_dt = request.max_dt;
  command_.iteration = std::uint32_t(request.iteration);
  command_.implicit = request.implicit;
  to_wire(in, wire_in_);
  link_.start_advance(command_, wire_in_);
}

WindowResult PeerParticipant::finish_advance(InterfaceData& out) {
  const fsi::DoneReport done = link_.finish_advance(wire_out_);
  from_wire(wire_out_, out);
  WindowResult r;
  r.compute_seconds = done.compute_seconds;
  r.substeps = std::int64_t(done.substeps);
  r.suggested_dt = done.suggested_dt;
  return r;
}

}  // namespace fsi::coupling
