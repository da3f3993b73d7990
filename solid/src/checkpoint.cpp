#include "fsi/solid/checkpoint.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

namespace {
// v2 added the spacing and the horizon factor (a restart names the key that changed); v3 the
// quasi-static state: the stable-step bookkeeping, the last solved load, and the motion of every
// particle (eroded ones).
constexpr char kMagic[8] = {'F', 'S', 'I', 'S', 'O', 'L', '3', '\0'};

struct Header {
  char magic[8];
  std::int64_t n_global, n_bonds, step, broken;
  double time, fracture_energy, spacing, horizon_factor;
  std::int64_t solved, solved_broke_checked, dt_break_level;
  double dt_limit;
};

// Bytes of a checkpoint with n particles and nb directed bonds: header, x y z vx vy vz, the
// solved load ex ey ez, the motion per particle, bond weights.
std::uint64_t file_bytes(std::int64_t n, std::int64_t nb) {
  return sizeof(Header) + 9 * std::uint64_t(n) * sizeof(double) + std::uint64_t(n) * sizeof(Motion) +
         std::uint64_t(nb) * sizeof(float);
}

std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Gathers a per-rank array into `out` on rank 0 (concatenated in rank order).
template <class T>
void gather(const SolidModel& m, const T* data, std::int64_t n, std::vector<T>& out) {
  std::vector<int> counts(std::size_t(m.nranks)), displs(std::size_t(m.nranks));
  const int bytes = int(n * std::int64_t(sizeof(T)));
  MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, m.comm);
  std::int64_t total = 0;
  if (m.rank == 0)
    for (std::size_t r = 0; r < counts.size(); ++r) {
      displs[r] = int(total);
      total += counts[r];
    }
  if (m.rank == 0) out.resize(std::size_t(total) / sizeof(T));
  MPI_Gatherv(data, bytes, MPI_BYTE, out.data(), counts.data(), displs.data(), MPI_BYTE, 0, m.comm);
}

// Rank 0's error (empty: none) on every rank, so all ranks throw together instead of waiting
// in the next collective for a rank that left.
void throw_on_all(const SolidModel& m, std::string error) {
  int n = int(error.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, m.comm);
  if (n == 0) return;
  error.resize(std::size_t(n));
  MPI_Bcast(error.data(), n, MPI_CHAR, 0, m.comm);
  throw UserError(error);
}

// Reads N doubles, refusing non-finite values (every rank reads the whole array, so every rank
// finds the same bad value), and keeps this rank's block.
void read_owned(std::ifstream& in, const SolidModel& m, std::vector<double>& buf, std::vector<double>& dst,
                const std::string& file, const char* name) {
  const std::size_t N = buf.size();
  in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(N * sizeof(double)));
  if (!in) throw UserError("cannot read " + file + " (" + name + "): " + std::strerror(errno));
  for (std::size_t i = 0; i < N; ++i)
    if (!std::isfinite(buf[i]))
      throw UserError(file + ": " + name + " of particle " + std::to_string(i) + " is " + text(buf[i]) +
                      " (damaged, or written after a blow-up)");
  std::copy(buf.begin() + std::ptrdiff_t(m.block.first), buf.begin() + std::ptrdiff_t(m.block.first + m.n_own),
            dst.begin());
}
}  // namespace

void write_checkpoint(const SolidModel& m, const std::filesystem::path& path) {
  std::int64_t nb = std::int64_t(m.bonds.size()), nb_g = 0;
  MPI_Allreduce(&nb, &nb_g, 1, MPI_INT64_T, MPI_SUM, m.comm);
  double fe = 0.0;
  MPI_Allreduce(&m.fracture_energy_local, &fe, 1, MPI_DOUBLE, MPI_SUM, m.comm);
  const std::int64_t broken = m.global_broken_bonds();
  std::string out;
  std::vector<double> buf;
  std::vector<float> wbuf;
  std::vector<Motion> mbuf;
  auto append = [&out](const void* p, std::size_t bytes) { out.append(static_cast<const char*>(p), bytes); };
  if (m.rank == 0) {
    out.reserve(file_bytes(std::int64_t(m.lattice.size()), nb_g));
    Header h{};
    std::memcpy(h.magic, kMagic, 8);
    h.n_global = std::int64_t(m.lattice.size());
    h.n_bonds = nb_g;
    h.step = m.step;
    h.broken = broken;
    h.time = m.time;
    h.fracture_energy = fe;
    h.spacing = m.params.spacing;
    h.horizon_factor = m.params.horizon_factor;
    h.solved = m.solved ? 1 : 0;
    h.solved_broke_checked = m.solved_broke_checked ? 1 : 0;
    h.dt_break_level = m.dt_break_level;
    h.dt_limit = m.dt_limit;
    append(&h, sizeof h);
  }
  for (const auto* a : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz, &m.solved_ex, &m.solved_ey, &m.solved_ez}) {
    gather(m, a->data(), m.n_own, buf);
    if (m.rank == 0) append(buf.data(), buf.size() * sizeof(double));
  }
  gather(m, m.motion.data(), m.n_own, mbuf);
  if (m.rank == 0) append(mbuf.data(), mbuf.size() * sizeof(Motion));
  gather(m, m.bonds.w.data(), nb, wbuf);
  std::string error;
  if (m.rank == 0) {
    append(wbuf.data(), wbuf.size() * sizeof(float));
    try {
      write_file_atomic(path, out);
    } catch (const UserError& e) {
      error = std::string("solid checkpoint: ") + e.what();
    }
  }
  throw_on_all(m, error);
}

void read_checkpoint(SolidModel& m, const std::filesystem::path& path) {
  const std::string file = "solid checkpoint '" + path.string() + "'";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError("cannot read " + file + ": " + std::strerror(errno));
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  Header h{};
  in.read(reinterpret_cast<char*>(&h), sizeof(h));
  std::int64_t nb = std::int64_t(m.bonds.size()), nb_g = 0;
  MPI_Allreduce(&nb, &nb_g, 1, MPI_INT64_T, MPI_SUM, m.comm);
  if (!in || std::memcmp(h.magic, kMagic, 6) != 0)
    throw UserError(file + " is not a solid checkpoint (no FSISOL header)");
  if (h.magic[6] != kMagic[6])
    throw UserError(file + " has format " + std::string(h.magic, 7) + ", this fsi-solid reads " +
                    std::string(kMagic, 7) + " (written by another version)");
  if (h.n_global < 0 || h.n_bonds < 0 || ec || size != file_bytes(h.n_global, h.n_bonds))
    throw UserError(file + " has " + std::to_string(size) + " bytes, its header (" + std::to_string(h.n_global) +
                    " particles, " + std::to_string(h.n_bonds) + " bonds) needs " +
                    std::to_string(file_bytes(h.n_global, h.n_bonds)) + " (truncated or damaged)");
  if (h.spacing != m.params.spacing)
    throw UserError("solid.spacing: " + file + " was written with spacing " + text(h.spacing) +
                    " m, the scene has " + text(m.params.spacing) + " m (restart with the scene that wrote it)");
  if (h.horizon_factor != m.params.horizon_factor)
    throw UserError("solid.horizon_factor: " + file + " was written with " + text(h.horizon_factor) +
                    ", the scene has " + text(m.params.horizon_factor));
  if (h.n_global != std::int64_t(m.lattice.size()) || h.n_bonds != nb_g)
    throw UserError(file + " holds " + std::to_string(h.n_global) + " particles and " + std::to_string(h.n_bonds) +
                    " bonds, the scene's solid has " + std::to_string(m.lattice.size()) + " and " +
                    std::to_string(nb_g) + ": its geometry (solid.geometry, dimension, regions) changed");
  if (!std::isfinite(h.time) || h.step < 0 || h.broken < 0 || h.broken > h.n_bonds ||
      !std::isfinite(h.fracture_energy) || !(h.dt_limit > 0.0) || !std::isfinite(h.dt_limit))
    throw UserError(file + " has a damaged header (time " + text(h.time) + " s, step " + std::to_string(h.step) +
                    ", broken bonds " + std::to_string(h.broken) + ", stable step " + text(h.dt_limit) + " s)");
  const auto N = std::size_t(h.n_global);
  std::vector<double> buf(N);
  const char* names[9] = {"x", "y", "z", "vx", "vy", "vz", "solved load x", "solved load y", "solved load z"};
  int q = 0;
  for (auto* a : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz, &m.solved_ex, &m.solved_ey, &m.solved_ez})
    read_owned(in, m, buf, *a, file, names[q++]);
  std::vector<Motion> mbuf(N);
  in.read(reinterpret_cast<char*>(mbuf.data()), std::streamsize(N * sizeof(Motion)));
  if (!in) throw UserError("cannot read the particle motions of " + file);
  for (std::size_t g = 0; g < N; ++g)  // every rank reads all motions: all refuse together
    if (std::uint8_t(mbuf[g]) > std::uint8_t(Motion::Fragment))
      throw UserError(file + " has a damaged particle motion (value " + std::to_string(int(mbuf[g])) +
                      " of particle " + std::to_string(g) + ")");
  // Material this scene removes at the start (loose clusters; with a quasi-static integrator also
  // mechanisms) stays removed for the whole run: a checkpoint that has it back was written by a
  // different scene, and restoring it would hand the solver the untreated medium.
  long long back = 0;
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i)
    back += m.motion[i] == Motion::Eroded && mbuf[std::size_t(m.block.first) + i] != Motion::Eroded;
  MPI_Allreduce(MPI_IN_PLACE, &back, 1, MPI_LONG_LONG, MPI_SUM, m.comm);
  if (back > 0)
    throw UserError("solid.dynamics: " + std::to_string(back) + " particles this scene removes at the start (loose " +
                    "material, and mechanisms when a phase is quasi-static) are not removed in " + file +
                    ": it was written by a run that did not remove them (a solid.dynamics = \"quasi-static\" " +
                    "setting, in [solid] or a [[schedule]] phase, adds the mechanism removal); restart with the " +
                    "scene that wrote it");
  for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
    m.motion[i] = mbuf[std::size_t(m.block.first) + i];
    if (m.motion[i] == Motion::Eroded) m.marker_allowed[i] = 0;
  }
  m.dt_limit = h.dt_limit;  // the stable step refreshed by breaking (SolidModel::refresh_stable_dt)
  m.dt_break_level = std::int32_t(h.dt_break_level);
  if (m.params.dt <= 0.0) m.dt = m.params.dt_safety * m.dt_limit;
  m.solved = h.solved != 0;
  m.solved_broke_checked = h.solved_broke_checked != 0;
  // Bond weights: this rank's bonds start after those of the lower ranks.
  std::int64_t first_bond = 0;
  MPI_Exscan(&nb, &first_bond, 1, MPI_INT64_T, MPI_SUM, m.comm);
  if (m.rank == 0) first_bond = 0;
  in.seekg(std::streamoff(first_bond) * std::streamoff(sizeof(float)), std::ios::cur);
  in.read(reinterpret_cast<char*>(m.bonds.w.data()), std::streamsize(std::size_t(nb) * sizeof(float)));
  long long bad = 0, first_bad = -1;
  for (std::int64_t b = 0; b < nb; ++b)
    if (!std::isfinite(m.bonds.w[std::size_t(b)])) {
      if (bad++ == 0) first_bad = first_bond + b;
    }
  long long bad_all[2] = {bad, first_bad < 0 ? h.n_bonds : first_bad}, bad_g[2] = {0, 0};
  MPI_Allreduce(&bad_all[0], &bad_g[0], 1, MPI_LONG_LONG, MPI_SUM, m.comm);
  MPI_Allreduce(&bad_all[1], &bad_g[1], 1, MPI_LONG_LONG, MPI_MIN, m.comm);
  if (!in) throw UserError("cannot read the bond weights of " + file);
  if (bad_g[0] > 0)
    throw UserError(file + ": " + std::to_string(bad_g[0]) + " bond weights are not finite (the first is bond " +
                    std::to_string(bad_g[1]) + "; damaged)");
  m.time = h.time;
  m.step = h.step;
  m.broken_bonds = m.rank == 0 ? h.broken : 0;
  m.fracture_energy_local = m.rank == 0 ? h.fracture_energy : 0.0;
  ++m.bond_epoch;
  m.contact.xb.clear();  // rebuilt at the next force evaluation
}

}  // namespace fsi::solid
