// Quasi-static crack paths (issue 8): which breaking order — every bond beyond s0 at once, or
// the most stretched first — gives crack paths that do not depend on the resolution and match
// a slowly loaded dynamic run. The notched plate of configs/verification/solid_qs_crack_path.toml
// (grips pulled apart at constant velocity) at each spacing of verify.spacings (m = δ/Δ fixed):
//   quasi-static, for each order: the linear probe gives the crack-start time t_qs (as in
//     verify_qs_notch); windows to t_qs (1 + k load_step), each breaking and re-equilibrating
//     until nothing more breaks, until the plate is split (the quasi-static crack arrests at
//     fixed grips: it has no inertia, so the load has to rise);
//   dynamic: velocity Verlet with light damping, started from the slowly loaded state at
//     0.99 t_qs (the linear solution: u = u_probe t/t_probe, v = u_probe/t_probe, which a slow
//     load reaches once the waves are damped), the grips moving on, stepped until the plate is
//     split and verify.propagation_time (several wave transits) more.
// The crack path: the reference midpoints of the broken bonds, least-squares line y = a + b x:
// angle atan(b), the line's height at the notch tip (verify.notch_tip_x), the tip (largest x)
// and the RMS scatter about the line. Checks: both orders against the dynamic run at every
// spacing, and verify.check_order between the first two spacings: |Δangle| ≤ angle_tolerance (deg),
// |Δheight| ≤ offset_tolerance (m), |Δtip| ≤ tip_tolerance (m). All figures of both orders
// are written as values.
#include <cmath>
#include <sstream>
#include <vector>

#include "fsi/solid/bond_kernel.hpp"
#include "fsi/solid/integrator.hpp"
#include "fsi/solid/quasi_static.hpp"
#include "fsi/timer.hpp"
#include "verify_common.hpp"

using namespace fsi;
using namespace fsi::solid;

namespace {
const config::Section kVerify{
    "verify",
    "quasi-static crack path case",
    {{"spacings", config::Type::RealList, "[1e-3]", "m", "resolutions (the horizon factor is kept)"},
     {"probe_time", config::Type::Real, "1e-3", "s", "time of the linear probe solve"},
     {"load_step", config::Type::Real, "0.02", "", "quasi-static windows end at t_qs (1 + k load_step)"},
     {"max_load_factor", config::Type::Real, "3.0", "", "quasi-static: last window end / t_qs"},
     {"plate_width", config::Type::Real, "0.05", "m", "x extent: split when the tip is within Δ of it"},
     {"propagation_time", config::Type::Real, "3e-4", "s", "dynamic: time stepped after the split"},
     {"max_steps", config::Type::Int, "200000", "", "cap on the dynamic run"},
     {"notch_tip_x", config::Type::Real, "0.015", "m", "notch tip (the path's height is taken there)"},
     {"orders", config::Type::StringList, "[\"all\", \"most_stretched\"]", "", "the breaking orders run"},
     {"check_order", config::Type::String, "\"all\"", "", "the order checked: all | most_stretched"},
     {"angle_tolerance", config::Type::Real, "5.0", "deg", "crack angle"},
     {"offset_tolerance", config::Type::Real, "2e-3", "m", "height of the path at the notch tip"},
     {"tip_tolerance", config::Type::Real, "5e-3", "m", "crack tip position"}}};

struct Path {
  double bonds = 0.0, angle_deg = 0.0, height = 0.0, tip = 0.0, rms = 0.0;
};

Path crack_path(const SolidModel& m, double x_notch) {
  double loc[6] = {0, 0, 0, 0, 0, 0}, g[6];  // n, Σx, Σy, Σxx, Σxy, Σyy
  double tip = -1e300;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    for (auto b = std::size_t(m.bonds.row[i]); b < std::size_t(m.bonds.row[i + 1]); ++b) {
      if (m.bonds.w[b] != 0.0f) continue;
      const auto j = std::size_t(m.bonds.nbr[b]);
      const double x = 0.5 * (m.X0[i] + m.X0[j]), y = 0.5 * (m.Y0[i] + m.Y0[j]);
      const double e[6] = {1.0, x, y, x * x, x * y, y * y};
      for (int k = 0; k < 6; ++k) loc[k] += e[k];
      tip = std::max(tip, x);
    }
  MPI_Allreduce(loc, g, 6, MPI_DOUBLE, MPI_SUM, m.comm);
  double gtip = 0.0;
  MPI_Allreduce(&tip, &gtip, 1, MPI_DOUBLE, MPI_MAX, m.comm);
  Path p;
  p.bonds = g[0];
  if (g[0] < 2.0) return p;
  const double n = g[0], sxx = g[3] - g[1] * g[1] / n, sxy = g[4] - g[1] * g[2] / n, syy = g[5] - g[2] * g[2] / n;
  const double slope = sxx > 0.0 ? sxy / sxx : 0.0, a = (g[2] - slope * g[1]) / n;
  p.angle_deg = std::atan(slope) * 180.0 / 3.14159265358979323846;
  p.height = a + slope * x_notch;
  p.tip = gtip;
  p.rms = std::sqrt(std::max(0.0, (syy - slope * sxy) / n));
  return p;
}

struct Run {
  Path path;
  double wall = 0.0, t_start = 0.0, rounds = 0.0, passes = 0.0;
};

// Linear probe: the displacement at t_probe (breaking off) and the crack-start time.
struct Probe {
  std::vector<double> ux, uy, uz;
  double t_qs = 0.0;
};
Probe probe(SolidParams p, double t_probe) {
  p.breaking = false;
  p.quasi_static = true;
  SolidModel m(p, MPI_COMM_WORLD);
  QuasiStatic qs(m);
  qs.advance(t_probe);
  Probe r;
  r.t_qs = t_probe * m.material.s0 / max_breakable_stretch(m);
  const auto no = std::size_t(m.n_own);
  r.ux.resize(no);
  r.uy.resize(no);
  r.uz.resize(no);
  for (std::size_t i = 0; i < no; ++i) {
    r.ux[i] = m.x[i] - m.X0[i];
    r.uy[i] = m.y[i] - m.Y0[i];
    r.uz[i] = m.z[i] - m.Z0[i];
  }
  return r;
}

Run quasi_static(SolidParams p, QuasiStaticParams::BreakOrder order, double t_qs, const config::Table& vt) {
  p.quasi_static = true;
  p.breaking = true;
  p.qs.break_order = order;
  const double w0 = wall_seconds(), x_notch = vt.real("notch_tip_x");
  const double tip_stop = vt.real("plate_width") - p.spacing;
  SolidModel m(p, MPI_COMM_WORLD);
  QuasiStatic qs(m);
  double rounds = 0.0, passes = 0.0;
  // Windows to t_qs (1 + k step), k = 1, 2, ...: at fixed grips the quasi-static crack arrests
  // (no inertia), so the load rises until the plate is split (tip within Δ of the far edge) or
  // verify.max_load_factor.
  Run r;
  const double step = vt.real("load_step"), fmax = vt.real("max_load_factor");
  for (int k = 1; 1.0 + step * k <= fmax * (1.0 + 1e-12); ++k) {
    qs.advance(t_qs * (1.0 + step * k));
    rounds += double(qs.stats().break_rounds_last);
    passes += double(qs.stats().passes_last);
    r.path = crack_path(m, x_notch);
    r.t_start = t_qs * (1.0 + step * k);  // the load at which the path below was reached
    if (r.path.tip >= tip_stop) break;
  }
  r.wall = wall_seconds() - w0;
  r.rounds = rounds;
  r.passes = passes;
  return r;
}

Run dynamic(SolidParams p, const Probe& pr, double t_probe, const config::Table& vt) {
  p.quasi_static = false;
  p.breaking = true;
  const double w0 = wall_seconds(), x_notch = vt.real("notch_tip_x");
  const double tip_stop = vt.real("plate_width") - p.spacing;
  SolidModel m(p, MPI_COMM_WORLD);
  const double t0 = 0.99 * pr.t_qs, s = t0 / t_probe;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    if (m.motion[i] != Motion::Free && m.motion[i] != Motion::Prescribed) continue;
    m.x[i] = m.X0[i] + s * pr.ux[i];
    m.y[i] = m.Y0[i] + s * pr.uy[i];
    m.z[i] = m.Z0[i] + s * pr.uz[i];
    m.vx[i] = pr.ux[i] / t_probe;
    m.vy[i] = pr.uy[i] / t_probe;
    m.vz[i] = pr.uz[i] / t_probe;
  }
  m.time = t0;
  VelocityVerlet verlet(m);
  const long max_steps = long(vt.integer("max_steps")), check_every = 20;
  const double t_end = vt.real("max_load_factor") * pr.t_qs, t_after = vt.real("propagation_time");
  long steps = 0;
  double t_break = -1.0, t_split = -1.0;
  Run r;
  // To the first break, then on (the grips keep moving) until the plate is split, and
  // propagation_time more (the crack's last bonds), or max_load_factor t_qs.
  while (steps < max_steps && m.time < t_end) {
    verlet.step(m.dt);
    ++steps;
    if (t_break < 0.0 && m.global_broken_bonds() > 0) t_break = m.time;
    if (t_break < 0.0 || steps % check_every) continue;
    if (t_split < 0.0 && crack_path(m, x_notch).tip >= tip_stop) t_split = m.time;
    if (t_split >= 0.0 && m.time >= t_split + t_after) break;
  }
  r.wall = wall_seconds() - w0;
  r.path = crack_path(m, x_notch);
  r.t_start = t_break;
  r.rounds = t_split;  // (dynamic: the time the plate was split, −1 if not)
  r.passes = double(steps);
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  return verify::run(argc, argv, [&] {
    auto c = verify::load_case(argc, argv, kVerify);
    const int rank = verify::rank_of(MPI_COMM_WORLD);
    const auto vt = c.scene.table("verify");
    const double wall0 = wall_seconds();
    Metrics metrics(c.scene_file);
    const SolidParams base = params_from_scene(c.scene);
    const auto spacings = vt.reals("spacings");
    const double t_probe = vt.real("probe_time"), x_notch = vt.real("notch_tip_x");
    const std::string check = vt.string("check_order");
    if (check != "all" && check != "most_stretched")
      throw UserError(c.scene_file + ": verify.check_order must be \"all\" or \"most_stretched\"");
    const double tol_angle = vt.real("angle_tolerance"), tol_h = vt.real("offset_tolerance"),
                 tol_tip = vt.real("tip_tolerance");
    struct Order {
      std::string name;
      QuasiStaticParams::BreakOrder order;
    };
    std::vector<Order> orders;
    for (const auto& name : vt.strings("orders")) {
      if (name != "all" && name != "most_stretched")
        throw UserError(c.scene_file + ": verify.orders: \"" + name + "\" is neither \"all\" nor \"most_stretched\"");
      orders.push_back({name, name == "all" ? QuasiStaticParams::BreakOrder::All
                                            : QuasiStaticParams::BreakOrder::MostStretched});
    }
    std::vector<Path> checked;  // check_order, per spacing
    for (std::size_t k = 0; k < spacings.size(); ++k) {
      SolidParams p = base;
      p.spacing = spacings[k];
      std::ostringstream tag;
      tag << "h" << k;
      const Probe pr = probe(p, t_probe);
      metrics.value(tag.str() + "_spacing_m", p.spacing);
      metrics.value(tag.str() + "_quasi_static_crack_start_time_s", pr.t_qs);
      const Run dyn = dynamic(p, pr, t_probe, vt);
      auto put = [&](const std::string& name, const Run& r) {
        const std::string t = tag.str() + "_" + name;
        metrics.value(t + "_broken_bonds", r.path.bonds);
        metrics.value(t + "_angle_deg", r.path.angle_deg);
        metrics.value(t + "_height_at_notch_m", r.path.height);
        metrics.value(t + "_tip_x_m", r.path.tip);
        metrics.value(t + "_rms_scatter_m", r.path.rms);
        metrics.value(t + "_wall_s", r.wall);
        metrics.value(t + (name == "dynamic" ? "_steps" : "_bond_passes"), r.passes);
        if (name != "dynamic") metrics.value(t + "_break_rounds", r.rounds);
      };
      put("dynamic", dyn);
      metrics.value(tag.str() + "_dynamic_crack_start_time_s", dyn.t_start);
      metrics.value(tag.str() + "_dynamic_split_at_load_over_start", dyn.rounds / pr.t_qs);
      for (const auto& o : orders) {
        const Run q = quasi_static(p, o.order, pr.t_qs, vt);
        put(o.name, q);
        metrics.value(tag.str() + "_" + o.name + "_split_at_load_over_start", q.t_start / pr.t_qs);
        if (o.name == check) checked.push_back(q.path);
        const std::string t = tag.str() + "_" + o.name + "_vs_dynamic";
        metrics.add({t + "_angle_deg", q.path.angle_deg, dyn.path.angle_deg, tol_angle, Check::Kind::AbsDiff});
        metrics.add({t + "_height_m", q.path.height, dyn.path.height, tol_h, Check::Kind::AbsDiff});
        metrics.add({t + "_tip_m", q.path.tip, dyn.path.tip, tol_tip, Check::Kind::AbsDiff});
        metrics.add({tag.str() + "_" + o.name + "_crack_grew", q.path.tip - x_notch, p.spacing, 0.0,
                     Check::Kind::AtLeast});
      }
    }
    if (checked.size() >= 2) {
      const std::string t = check + "_h0_vs_h1";
      metrics.add({t + "_angle_deg", checked[1].angle_deg, checked[0].angle_deg, tol_angle, Check::Kind::AbsDiff});
      metrics.add({t + "_height_m", checked[1].height, checked[0].height, tol_h, Check::Kind::AbsDiff});
      metrics.add({t + "_tip_m", checked[1].tip, checked[0].tip, tol_tip, Check::Kind::AbsDiff});
    }
    verify::report(metrics, c.out, wall_seconds() - wall0, rank);
    return metrics.passed();
  });
}
