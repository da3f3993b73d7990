#include "fsi/solid/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "fsi/error.hpp"
#include "fsi/output.hpp"
#include "fsi/solid/model.hpp"

namespace fsi::solid {

namespace {
// Version 2 adds the quasi-static state: motion per particle (eroded ones), the last solved
// load and its flags. Version 1 files (dynamic runs) are still read.
constexpr char kMagic1[8] = {'F', 'S', 'I', 'S', 'O', 'L', '1', '\0'};
constexpr char kMagic[8] = {'F', 'S', 'I', 'S', 'O', 'L', '2', '\0'};

struct Header {
  char magic[8];
  std::int64_t n_global, n_bonds, step, broken;
  double time, fracture_energy;
};

struct HeaderV2 {
  std::int64_t solved, solved_broke_checked, dt_break_level;
  double dt_limit;
};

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
}  // namespace

void write_checkpoint(const SolidModel& m, const std::filesystem::path& path) {
  std::int64_t nb = std::int64_t(m.bonds.size()), nb_g = 0;
  MPI_Allreduce(&nb, &nb_g, 1, MPI_INT64_T, MPI_SUM, m.comm);
  double fe = 0.0;
  MPI_Allreduce(&m.fracture_energy_local, &fe, 1, MPI_DOUBLE, MPI_SUM, m.comm);
  const std::int64_t broken = m.global_broken_bonds();
  std::ostringstream out(std::ios::binary);
  std::vector<double> buf;
  std::vector<float> wbuf;
  if (m.rank == 0) {
    Header h{};
    std::memcpy(h.magic, kMagic, 8);
    h.n_global = std::int64_t(m.lattice.size());
    h.n_bonds = nb_g;
    h.step = m.step;
    h.broken = broken;
    h.time = m.time;
    h.fracture_energy = fe;
    out.write(reinterpret_cast<const char*>(&h), sizeof(h));
    const HeaderV2 h2{m.solved ? 1 : 0, m.solved_broke_checked ? 1 : 0, m.dt_break_level, m.dt_limit};
    out.write(reinterpret_cast<const char*>(&h2), sizeof(h2));
  }
  for (const auto* a : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz}) {
    gather(m, a->data(), m.n_own, buf);
    if (m.rank == 0) out.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size() * sizeof(double)));
  }
  for (const auto* a : {&m.solved_ex, &m.solved_ey, &m.solved_ez}) {
    gather(m, a->data(), m.n_own, buf);
    if (m.rank == 0) out.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size() * sizeof(double)));
  }
  std::vector<Motion> mbuf;
  gather(m, m.motion.data(), m.n_own, mbuf);
  if (m.rank == 0) out.write(reinterpret_cast<const char*>(mbuf.data()), std::streamsize(mbuf.size() * sizeof(Motion)));
  gather(m, m.bonds.w.data(), nb, wbuf);
  if (m.rank == 0) {
    out.write(reinterpret_cast<const char*>(wbuf.data()), std::streamsize(wbuf.size() * sizeof(float)));
    write_file_atomic(path, out.str());
  }
  MPI_Barrier(m.comm);
}

void read_checkpoint(SolidModel& m, const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError("solid.restart: cannot read checkpoint '" + path.string() + "'");
  Header h{};
  in.read(reinterpret_cast<char*>(&h), sizeof(h));
  std::int64_t nb = std::int64_t(m.bonds.size()), nb_g = 0;
  MPI_Allreduce(&nb, &nb_g, 1, MPI_INT64_T, MPI_SUM, m.comm);
  const bool v2 = in && std::memcmp(h.magic, kMagic, 8) == 0;
  if (!in || (!v2 && std::memcmp(h.magic, kMagic1, 8) != 0))
    throw UserError("solid.restart: '" + path.string() + "' is not a solid checkpoint");
  HeaderV2 h2{0, 0, 0, m.dt_limit};
  if (v2) in.read(reinterpret_cast<char*>(&h2), sizeof(h2));
  if (h.n_global != std::int64_t(m.lattice.size()) || h.n_bonds != nb_g)
    throw UserError("solid.restart: checkpoint '" + path.string() +
                    "' was written for another geometry / spacing / horizon");
  const auto N = std::size_t(h.n_global);
  std::vector<double> buf(N);
  for (auto* a : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz}) {
    in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(N * sizeof(double)));
    std::copy(buf.begin() + std::ptrdiff_t(m.block.first), buf.begin() + std::ptrdiff_t(m.block.first + m.n_own),
              a->begin());
  }
  if (v2) {
    for (auto* a : {&m.solved_ex, &m.solved_ey, &m.solved_ez}) {
      in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(N * sizeof(double)));
      std::copy(buf.begin() + std::ptrdiff_t(m.block.first),
                buf.begin() + std::ptrdiff_t(m.block.first + m.n_own), a->begin());
    }
    std::vector<Motion> mbuf(N);
    in.read(reinterpret_cast<char*>(mbuf.data()), std::streamsize(N * sizeof(Motion)));
    for (std::size_t i = 0; i < std::size_t(m.n_own); ++i) {
      m.motion[i] = mbuf[std::size_t(m.block.first) + i];
      if (m.motion[i] == Motion::Eroded) m.marker_allowed[i] = 0;
    }
  }
  m.dt_limit = h2.dt_limit;  // the stable step refreshed by breaking (SolidModel::refresh_stable_dt)
  m.dt_break_level = std::int32_t(h2.dt_break_level);
  if (m.params.dt <= 0.0) m.dt = m.params.dt_safety * m.dt_limit;
  m.solved = h2.solved != 0;
  m.solved_broke_checked = h2.solved_broke_checked != 0;
  // Bond weights: this rank's bonds start after those of the lower ranks.
  std::int64_t first_bond = 0;
  MPI_Exscan(&nb, &first_bond, 1, MPI_INT64_T, MPI_SUM, m.comm);
  if (m.rank == 0) first_bond = 0;
  in.seekg(std::streamoff(first_bond) * std::streamoff(sizeof(float)), std::ios::cur);
  in.read(reinterpret_cast<char*>(m.bonds.w.data()), std::streamsize(std::size_t(nb) * sizeof(float)));
  if (!in) throw UserError("solid.restart: checkpoint '" + path.string() + "' is truncated");
  m.time = h.time;
  m.step = h.step;
  m.broken_bonds = m.rank == 0 ? h.broken : 0;
  m.fracture_energy_local = m.rank == 0 ? h.fracture_energy : 0.0;
  ++m.bond_epoch;
  m.contact.xb.clear();  // rebuilt at the next force evaluation
}

}  // namespace fsi::solid
