#pragma once
// One brick of the fluid decomposed over MPI ranks (particles/bricks.h; DESIGN.md "SPH over
// ranks"). The local arrays hold the brick's own particles first, in the order of their
// global ids (fluid before wall: wall ids come after fluid ids), then its ghosts, copies of
// other ranks' particles, in id order. Every loop of a step runs over the own particles; the
// pair passes read the ghosts' r, v and stresses, which the owners send every step
// (exchange_ghosts). At a list rebuild particles migrate to the brick of their cell
// (migrate), each brick receives as ghosts every particle in the cells its scans can visit
// (push_ghosts), and the list is built over the brick's particles and ghosts.
//
// The same bits at any rank count. A particle's row of the neighbour list is the 3^D stencil
// of the global cell grid scanned in a fixed order, the members of a cell in id order
// (neighbours.h): a brick holds every member of every cell its scans visit, in id order, so
// each row is the one-process row, entry for entry. The pair sums run over the row in fixed
// lanes, every noise is keyed by global ids (the dumbbells' by particle id, the SDPD pairs' by
// both ids), ghosts carry the owner's values bit for bit (positions in the box, unshifted: the
// Lees–Edwards image is formed in the pair loop as on one process), and the rebuild is decided
// on the largest displacement of all ranks. So a brick's own particles take the very steps
// they take on one process. Box sums are not split: the whole state is gathered on the leader
// (gather), which sums in id order as one process does (the wall forces per particle, then in
// id order: walls.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "particles/fluid/particles_of.h"
#include "particles/fluid/state.h"

namespace qflow::particles {
namespace {

// Adds the wall time of its scope to `total` (the decomposition's times, fluid.h).
class Stopwatch {
 public:
  explicit Stopwatch(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  Stopwatch(const Stopwatch&) = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

// The arrays a particle carries from brick to brick and into a checkpoint: those the state
// table marks checkpointed (fluid/state.h), per particle or per particle and dumbbell.
template <int D, class Terms>
template <class Visit>
void FluidParticlesOf<D, Terms>::for_each_carried_array(Visit&& visit) {
  for_each_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(std::declval<FluidParticlesOf&>().*member)>;
    if constexpr (std::is_same_v<typename R::Element, double>)
      if (row.checkpointed && row.length != Length::list_entries) visit(row, member);
  });
}

// The fields of a ghost that the pair passes read: after the drift its position and velocity
// (motion); after scale_stresses what the rates' pass reads of particle j (stresses).
template <int D, class Terms>
template <class Self, class Visit>
void FluidParticlesOf<D, Terms>::for_each_ghost_field(Self& self, GhostFields fields, Visit&& visit) {
  auto each = [&](auto& components) {
    for (auto& c : components) visit(c);
  };
  if (fields == GhostFields::motion) {
    each(self.r_);
    each(self.v_);
    return;
  }
  if (fields == GhostFields::polymer_stress) {
    each(self.polymer_stress_);
    return;
  }
  each(self.scaled_stress_);
  visit(self.volume_);
  if constexpr (Terms::artificial_stress) each(self.artificial_stress_);
  if constexpr (Terms::thermal) {
    visit(self.temperature_);
    visit(self.scaled_pressure_);
  }
  if constexpr (Terms::diffusing) {
    visit(self.theta_n_);
    visit(self.exchange_potential_);
  }
}

// A particle's record, the one layout of migration, gathers and deal-outs: its id, then for
// every carried array, component by component, its value (Q: one value per dumbbell).
// array_of(row, member, component) names the component's array, the fluid's own or a whole
// state's (FluidCheckpoint); visit(array, per) sees each with its values per particle.
template <int D, class Terms>
template <class ArrayOf, class Visit>
inline void FluidParticlesOf<D, Terms>::for_each_record_array(ArrayOf&& array_of, Visit&& visit) const {
  for_each_carried_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(std::declval<FluidParticlesOf&>().*member)>;
    for (int c = 0; c < R::count; ++c)
      visit(array_of(row, member, c), row.length == Length::dumbbells ? parameters_.dumbbells : std::size_t{1});
  });
}

// The fluid's own arrays, as for_each_record_array names them.
template <int D, class Terms>
inline auto FluidParticlesOf<D, Terms>::own_arrays() const {
  return [this](const ArrayRow&, auto member, int c) -> const std::vector<double>& {
    return Row<decltype(this->*member)>::get(this->*member, c);
  };
}

template <int D, class Terms>
inline std::size_t FluidParticlesOf<D, Terms>::record_width() const {
  std::size_t width = 1;
  for_each_record_array(own_arrays(), [&](const std::vector<double>&, std::size_t per) { width += per; });
  return width;
}

// Appends the record of particle `id`, entry i of arrays that hold `stride` particles.
template <int D, class Terms>
template <class ArrayOf>
inline void FluidParticlesOf<D, Terms>::append_record(std::size_t i, double id, std::size_t stride, ArrayOf&& array_of,
                                                      std::vector<double>& out) const {
  out.push_back(id);
  for_each_record_array(array_of, [&](const std::vector<double>& a, std::size_t per) {
    for (std::size_t k = 0; k < per; ++k) out.push_back(a[k * stride + i]);
  });
}

// Entry i of arrays of `stride` particles from records[i], each array grown to its length.
template <int D, class Terms>
template <class ArrayOf>
inline void FluidParticlesOf<D, Terms>::fill_from_records(const std::vector<const double*>& records, std::size_t stride,
                                                          ArrayOf&& array_of) const {
  std::size_t value = 1;
  for_each_record_array(array_of, [&](std::vector<double>& a, std::size_t per) {
    if (a.size() < stride * per) a.resize(stride * per);
    for (std::size_t i = 0; i < records.size(); ++i)
      for (std::size_t k = 0; k < per; ++k) a[k * stride + i] = records[i][value + k];
    value += per;
  });
}

// Local particle i's record, from the fluid's arrays.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::pack_record(std::size_t i, std::vector<double>& out) const {
  append_record(i, id(i), owned_, own_arrays(), out);
}

// The brick's own particles from their records (sorted by id), and no ghosts yet: every
// per-particle array sized to them (the scratch arrays too), the carried ones filled.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::set_particles(const std::vector<const double*>& records, std::size_t ghosts) {
  const std::size_t m = records.size(), nd = parameters_.dumbbells;  // records in id order
  owned_ = m;
  ids_.resize(m + ghosts);
  for (std::size_t i = 0; i < m; ++i) ids_[i] = static_cast<std::uint32_t>(records[i][0]);
  owned_fluid_ = static_cast<std::size_t>(
      std::lower_bound(ids_.begin(), ids_.begin() + static_cast<std::ptrdiff_t>(m), fluid_particles()) - ids_.begin());
  for_each_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(this->*member)>;
    if (row.length == Length::list_entries) return;
    for (int c = 0; c < R::count; ++c)
      R::get(this->*member, c).resize(row.length == Length::dumbbells ? m * nd : m + ghosts);
  });
  fill_from_records(records, m, [&](const ArrayRow&, auto member, int c) -> std::vector<double>& {
    return Row<decltype(this->*member)>::get(this->*member, c);
  });
}

// The cell of the neighbour list's grid that holds local particle i (neighbours.h).
template <int D, class Terms>
inline std::array<int, 3> FluidParticlesOf<D, Terms>::cell_of(std::size_t i) const {
  double x[D];
  for (int a = 0; a < D; ++a) x[a] = r_[a][i];
  const int cells = bricks_->cells();
  const std::array<int, D> c = NeighbourList<D>::cell_coordinates(x, cells, box_.length / cells);
  return {c[0], c[1], D == 3 ? c[D - 1] : 0};
}

// At a rebuild: every own particle whose cell now lies in another brick goes to that brick
// with its whole record; the brick's particles are then those that stayed and those that
// arrived, in id order.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::migrate() {
  const Stopwatch watch(times_.rebuild_s);
  const int self = team_.rank();
  std::vector<std::vector<double>> leaving(static_cast<std::size_t>(team_.size()));
  std::vector<double> staying;
  for (std::size_t i = 0; i < owned_; ++i) {
    const int brick = bricks_->rank_of(cell_of(i));
    pack_record(i, brick == self ? staying : leaving[static_cast<std::size_t>(brick)]);
  }
  const std::vector<std::vector<double>> arrived = team_.all_to_all(leaving);
  const std::size_t width = record_width();
  std::vector<const double*> records;
  for (std::size_t k = 0; k < staying.size(); k += width) records.push_back(staying.data() + k);
  for (const std::vector<double>& from : arrived)
    for (std::size_t k = 0; k < from.size(); k += width) records.push_back(from.data() + k);
  std::sort(records.begin(), records.end(), [](const double* a, const double* b) { return a[0] < b[0]; });
  set_particles(records, 0);
}

// At a rebuild, after migrate: each own particle's id, r and v to every rank whose scans may
// visit its cell (Bricks::ghost_destinations, at the Lees–Edwards offset of now), and the
// ghosts received, in id order, after the own particles. The halo's lists follow: what this
// brick sends each rank, and which slots each rank fills, every exchange until the next rebuild.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::push_ghosts() {
  const Stopwatch watch(times_.rebuild_s);
  const std::size_t ranks = static_cast<std::size_t>(team_.size());
  const double cell = box_.length / bricks_->cells();
  const bool sheared = box_.shear_rate != 0.0;
  std::vector<std::vector<double>> out(ranks);
  std::vector<std::vector<std::uint32_t>> sent(ranks);
  std::unordered_map<int, std::vector<int>> destinations;  // of each cell met, by its linear index
  for (std::size_t i = 0; i < owned_; ++i) {
    const std::array<int, 3> c = cell_of(i);
    const int key = c[0] + bricks_->cells() * (c[1] + bricks_->cells() * c[2]);
    auto found = destinations.find(key);
    if (found == destinations.end())
      found = destinations.emplace(key, bricks_->ghost_destinations(c, sheared, box_.offset / cell,
                                                                     parameters_.list_radius() / cell, team_.rank())).first;
    for (const int q : found->second) {
      std::vector<double>& to = out[static_cast<std::size_t>(q)];
      to.push_back(id(i));
      for (int a = 0; a < D; ++a) to.push_back(r_[a][i]);
      for (int a = 0; a < D; ++a) to.push_back(v_[a][i]);
      sent[static_cast<std::size_t>(q)].push_back(static_cast<std::uint32_t>(i));
    }
  }
  const std::vector<std::vector<double>> in = team_.all_to_all(out);
  struct Ghost {
    const double* values;
    int owner;
  };
  std::vector<Ghost> ghosts;
  for (std::size_t q = 0; q < ranks; ++q)
    for (std::size_t k = 0; k < in[q].size(); k += 1 + 2 * D) ghosts.push_back({in[q].data() + k, static_cast<int>(q)});
  std::sort(ghosts.begin(), ghosts.end(), [](const Ghost& a, const Ghost& b) { return a.values[0] < b.values[0]; });
  const std::size_t local = owned_ + ghosts.size();
  for_each_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(this->*member)>;
    if (row.length == Length::particles)
      for (int c = 0; c < R::count; ++c) R::get(this->*member, c).resize(local);
  });
  ids_.resize(local);
  std::vector<std::vector<std::uint32_t>> slots(ranks);
  for (std::size_t k = 0; k < ghosts.size(); ++k) {
    const std::size_t slot = owned_ + k;
    ids_[slot] = static_cast<std::uint32_t>(ghosts[k].values[0]);
    for (int a = 0; a < D; ++a) {
      r_[a][slot] = ghosts[k].values[1 + a];
      v_[a][slot] = ghosts[k].values[1 + D + a];
    }
    slots[static_cast<std::size_t>(ghosts[k].owner)].push_back(static_cast<std::uint32_t>(slot));
  }
  halo_sends_.clear();
  halo_receives_.clear();
  for (std::size_t q = 0; q < ranks; ++q) {
    if (!sent[q].empty()) halo_sends_.emplace_back(static_cast<int>(q), std::move(sent[q]));
    if (!slots[q].empty()) halo_receives_.emplace_back(static_cast<int>(q), std::move(slots[q]));
  }
}

// The ghosts' fields from their owners (nothing on one process): each rank sends every rank
// of its halo the fields of the particles it holds there, and fills its ghost slots.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::exchange_ghosts(GhostFields fields) {
  if (!decomposed()) return;
  const Stopwatch watch(times_.halo_s);
  const std::size_t width = ghost_values(fields);
  std::vector<ranks::Team::Parcel> sends, receives;
  for (const auto& halo : halo_sends_) {
    const std::vector<std::uint32_t>& particles = halo.second;  // named: clang 14 captures no structured binding
    ranks::Team::Parcel parcel{halo.first, {}};
    parcel.values.reserve(width * particles.size());
    for_each_ghost_field(*this, fields, [&](const std::vector<double>& a) {
      for (const std::uint32_t i : particles) parcel.values.push_back(a[i]);
    });
    sends.push_back(std::move(parcel));
  }
  for (const auto& [rank, slots] : halo_receives_) receives.push_back({rank, std::vector<double>(width * slots.size())});
  team_.exchange(sends, receives);
  for (std::size_t q = 0; q < receives.size(); ++q) {
    const std::vector<std::uint32_t>& slots = halo_receives_[q].second;
    std::size_t at = 0;
    for_each_ghost_field(*this, fields, [&](std::vector<double>& a) {
      for (const std::uint32_t slot : slots) a[slot] = receives[q].values[at++];
    });
  }
}

template <int D, class Terms>
inline FluidParticles::Halo FluidParticlesOf<D, Terms>::halo() const {
  if (!decomposed()) return {};
  Halo h = times_;
  h.ghosts = ids_.size() - owned_;
  h.ranks = halo_receives_.size();
  h.values_per_ghost = ghost_values(GhostFields::motion) + ghost_values(GhostFields::stresses);
  return h;
}

// The values a ghost takes in one exchange of `fields`.
template <int D, class Terms>
inline std::size_t FluidParticlesOf<D, Terms>::ghost_values(GhostFields fields) const {
  std::size_t values = 0;
  for_each_ghost_field(*this, fields, [&](const std::vector<double>&) { ++values; });
  return values;
}

template <int D, class Terms>
inline std::size_t FluidParticlesOf<D, Terms>::owned_slot(std::size_t global) const {
  if (!decomposed()) return global < owned_ ? global : SIZE_MAX;
  const auto end = ids_.begin() + static_cast<std::ptrdiff_t>(owned_);
  const auto found = std::lower_bound(ids_.begin(), end, global);
  return found != end && *found == global ? static_cast<std::size_t>(found - ids_.begin()) : SIZE_MAX;
}

// Each own particle's part of the pressure tensor (diagnostics.h: particle_pressure), after
// the ghosts' velocities are brought to the step's end (the step's last kick moved the own).
template <int D, class Terms>
inline std::vector<double> FluidParticlesOf<D, Terms>::pressure_parts() {
  exchange_ghosts(GhostFields::motion);
  std::vector<double> parts;
  parts.reserve(10 * owned_);
  for (std::size_t i = 0; i < owned_; ++i) {
    parts.push_back(id(i));
    const Eigen::Matrix3d p = particle_pressure(i);
    parts.insert(parts.end(), p.data(), p.data() + 9);
  }
  return parts;
}

// Each own fluid particle's polymer force (diagnostics.h: particle_polymer_force), with the
// ghosts' tau from their owners.
template <int D, class Terms>
inline std::vector<double> FluidParticlesOf<D, Terms>::polymer_force_parts() {
  exchange_ghosts(GhostFields::motion);
  for (auto& c : polymer_stress_) c.resize(ids_.size());
  for (std::size_t i = 0; i < owned_; ++i) {
    const Eigen::Matrix3d tau = particle_polymer_stress(i);
    for (int c = 0; c < 9; ++c) polymer_stress_[static_cast<std::size_t>(c)][i] = tau(c);
  }
  exchange_ghosts(GhostFields::polymer_stress);
  std::vector<Eigen::Matrix3d> tau(ids_.size());
  for (std::size_t i = 0; i < ids_.size(); ++i)
    for (int c = 0; c < 9; ++c) tau[i](c) = polymer_stress_[static_cast<std::size_t>(c)][i];
  std::vector<double> parts;
  parts.reserve(4 * owned_fluid_);
  for (std::size_t i = 0; i < owned_fluid_; ++i) {
    parts.push_back(id(i));
    const Eigen::Vector3d f = particle_polymer_force(i, tau);
    parts.insert(parts.end(), f.data(), f.data() + 3);
  }
  return parts;
}

// Every rank's own particles (their records, rows in global ids and wall shares) on the leader,
// assembled in id order into the checkpoint the fluid on one process would write.
template <int D, class Terms>
inline FluidCheckpoint FluidParticlesOf<D, Terms>::gather(bool rows) const {
  std::vector<double> mine{static_cast<double>(owned_)};
  for (std::size_t i = 0; i < owned_; ++i) pack_record(i, mine);
  for (std::size_t i = 0; i < owned_; ++i) mine.push_back(rows ? static_cast<double>(list_.size(i)) : 0.0);
  for (std::size_t i = 0; i < owned_ && rows; ++i)
    for (std::size_t k = 0; k < list_.size(i); ++k) mine.push_back(id(list_.begin(i)[k]));
  mine.push_back(static_cast<double>(walls_.shares().size()));
  for (const Walls::Share& s : walls_.shares()) {
    mine.push_back(s.particle);
    mine.insert(mine.end(), s.force.begin(), s.force.end());
  }
  const std::vector<double> all = team_.gather(mine);
  if (!team_.leader()) return {};

  const std::size_t m = particles(), width = record_width();
  std::vector<const double*> record(m), row(m);
  std::vector<std::size_t> row_length(m);
  std::vector<Walls::Share> shares;
  for (std::size_t at = 0; at < all.size();) {  // one rank's part after the other
    const auto count = static_cast<std::size_t>(all[at++]);
    std::vector<std::size_t> own(count);
    for (std::size_t k = 0; k < count; at += width, ++k) {
      own[k] = static_cast<std::size_t>(all[at]);
      record[own[k]] = all.data() + at;
    }
    for (std::size_t k = 0; k < count; ++k) row_length[own[k]] = static_cast<std::size_t>(all[at++]);
    for (std::size_t k = 0; k < count; ++k) {
      row[own[k]] = all.data() + at;
      at += row_length[own[k]];
    }
    const auto sharing = static_cast<std::size_t>(all[at++]);
    for (std::size_t k = 0; k < sharing; ++k, at += 7) {
      Walls::Share s{static_cast<std::uint32_t>(all[at]), {}};
      std::copy_n(all.data() + at + 1, 6, s.force.begin());
      shares.push_back(s);
    }
  }
  FluidCheckpoint c;
  fill_from_records(record, m, [&](const ArrayRow& r, auto, int k) -> std::vector<double>& {
    return c.arrays[component_name(r, k)];
  });
  std::sort(shares.begin(), shares.end(), [](const Walls::Share& a, const Walls::Share& b) { return a.particle < b.particle; });
  c.arrays["wall_force"] = wall_shares_current_ ? Walls::sum_shares(shares) : walls_.forces();
  c.steps = steps_taken_;
  c.list_builds = list_builds_;
  c.offset = box_.offset;
  c.time_since_build = time_since_build_;
  c.list_radius = list_.radius();
  if (!rows) return c;
  std::vector<double>& offsets = c.arrays["list_offsets"];
  std::vector<double>& indices = c.arrays["list_indices"];
  offsets.assign(1, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    indices.insert(indices.end(), row[i], row[i] + row_length[i]);
    offsets.push_back(static_cast<double>(indices.size()));
  }
  return c;
}

// The leader plans from the whole state: each particle to the brick of its cell now, each
// brick's ghosts the entries of its rows that other bricks own (the rows a checkpoint holds
// were built at the last rebuild, so they are kept as they stand, not rebuilt: the same sums
// as on one process), and what each brick sends whom (deal_out); each rank takes its share
// (take_share), then the ghosts' fields come from their owners.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::distribute(const FluidCheckpoint* whole, double kicked) {
  std::vector<std::vector<double>> messages(static_cast<std::size_t>(team_.size()));
  if (team_.leader()) messages = deal_out(*whole);
  take_share(team_.all_to_all(messages)[0]);
  elapsed_since_pass_ = kicked;
  wall_shares_current_ = false;
  exchange_ghosts(GhostFields::motion);
  exchange_ghosts(GhostFields::stresses);
}

// One message to each rank:
//   [steps, list_builds, offset, time_since_build, list_radius, wall_force (6),
//    own count, own records, own row lengths, own rows (global ids),
//    ghost count, ghost ids, ghost owners, halo ranks, then per rank: its rank, count, ids]
template <int D, class Terms>
inline std::vector<std::vector<double>> FluidParticlesOf<D, Terms>::deal_out(const FluidCheckpoint& c) const {
  const std::size_t ranks = static_cast<std::size_t>(team_.size()), m = particles();
  const char* axis[] = {"position_x", "position_y", "position_z"};
  std::vector<int> owner(m);
  const int cells = bricks_->cells();
  for (std::size_t i = 0; i < m; ++i) {
    double x[D];
    for (int a = 0; a < D; ++a) x[a] = c.arrays.at(axis[a])[i];
    const std::array<int, D> cell = NeighbourList<D>::cell_coordinates(x, cells, box_.length / cells);
    owner[i] = bricks_->rank_of({cell[0], cell[1], D == 3 ? cell[D - 1] : 0});
  }
  const std::vector<double>& offsets = c.arrays.at("list_offsets");
  const std::vector<double>& indices = c.arrays.at("list_indices");
  std::vector<std::vector<std::uint32_t>> own(ranks), ghosts(ranks);
  for (std::size_t i = 0; i < m; ++i) {
    const auto r = static_cast<std::size_t>(owner[i]);
    own[r].push_back(static_cast<std::uint32_t>(i));
    for (auto k = static_cast<std::size_t>(offsets[i]); k < static_cast<std::size_t>(offsets[i + 1]); ++k) {
      const auto j = static_cast<std::uint32_t>(indices[k]);
      if (owner[j] != owner[i]) ghosts[r].push_back(j);
    }
  }
  // sends[q]: what q sends each rank r, in id order (r ascending, then its ghosts ascending).
  std::vector<std::vector<std::pair<int, std::vector<std::uint32_t>>>> sends(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    std::sort(ghosts[r].begin(), ghosts[r].end());
    ghosts[r].erase(std::unique(ghosts[r].begin(), ghosts[r].end()), ghosts[r].end());
    for (const std::uint32_t j : ghosts[r]) {
      auto& list = sends[static_cast<std::size_t>(owner[j])];
      if (list.empty() || list.back().first != static_cast<int>(r)) list.emplace_back(static_cast<int>(r), std::vector<std::uint32_t>{});
      list.back().second.push_back(j);
    }
  }
  std::vector<std::vector<double>> messages(ranks);
  for (std::size_t r = 0; r < ranks; ++r) {
    std::vector<double>& out = messages[r];
    out = {static_cast<double>(c.steps), static_cast<double>(c.list_builds), c.offset, c.time_since_build, c.list_radius};
    const std::vector<double>& walls = c.arrays.at("wall_force");
    out.insert(out.end(), walls.begin(), walls.end());
    out.push_back(static_cast<double>(own[r].size()));
    for (const std::uint32_t i : own[r]) pack_checkpoint_record(c, i, out);
    for (const std::uint32_t i : own[r]) out.push_back(offsets[i + 1] - offsets[i]);
    for (const std::uint32_t i : own[r])
      out.insert(out.end(), indices.begin() + static_cast<std::ptrdiff_t>(offsets[i]),
                 indices.begin() + static_cast<std::ptrdiff_t>(offsets[i + 1]));
    out.push_back(static_cast<double>(ghosts[r].size()));
    out.insert(out.end(), ghosts[r].begin(), ghosts[r].end());
    for (const std::uint32_t j : ghosts[r]) out.push_back(owner[j]);
    out.push_back(static_cast<double>(sends[r].size()));
    for (const auto& [to, list] : sends[r]) {
      out.push_back(to);
      out.push_back(static_cast<double>(list.size()));
      out.insert(out.end(), list.begin(), list.end());
    }
  }
  return messages;
}

// Particle i's record from the whole state c.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::pack_checkpoint_record(const FluidCheckpoint& c, std::size_t i,
                                                               std::vector<double>& out) const {
  append_record(i, static_cast<double>(i), particles(), [&](const ArrayRow& row, auto, int k) -> const std::vector<double>& {
    return c.arrays.at(component_name(row, k));
  }, out);
}

// This rank's message of deal_out: its particles, their rows in local slots, its ghosts (ids
// only: their fields follow by exchange) and its halo's lists.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::take_share(const std::vector<double>& in) {
  const std::size_t ranks = static_cast<std::size_t>(team_.size());
  std::size_t at = 0;
  auto next = [&]() { return in[at++]; };
  steps_taken_ = static_cast<std::uint64_t>(next());
  list_builds_ = static_cast<std::uint64_t>(next());
  box_.offset = next();
  time_since_build_ = next();
  const double radius = next();
  walls_.forces().assign(in.begin() + static_cast<std::ptrdiff_t>(at), in.begin() + static_cast<std::ptrdiff_t>(at + 6));
  at += 6;
  const auto count = static_cast<std::size_t>(next());
  const std::size_t width = record_width();
  std::vector<const double*> records(count);
  for (std::size_t k = 0; k < count; ++k, at += width) records[k] = in.data() + at;
  const std::size_t rows_at = at;
  at += count;
  std::size_t entries = 0;
  for (std::size_t k = 0; k < count; ++k) entries += static_cast<std::size_t>(in[rows_at + k]);
  const std::size_t entries_at = at;
  at += entries;
  const auto ghost_count = static_cast<std::size_t>(next());
  set_particles(records, ghost_count);
  std::vector<std::vector<std::uint32_t>> slots(ranks);
  for (std::size_t k = 0; k < ghost_count; ++k) ids_[owned_ + k] = static_cast<std::uint32_t>(in[at + k]);
  for (std::size_t k = 0; k < ghost_count; ++k)
    slots[static_cast<std::size_t>(in[at + ghost_count + k])].push_back(static_cast<std::uint32_t>(owned_ + k));
  at += 2 * ghost_count;
  auto local_slot = [&](std::uint32_t global) {  // an own particle's or a ghost's slot
    const std::size_t own = owned_slot(global);
    if (own != SIZE_MAX) return static_cast<std::uint32_t>(own);
    const auto first = ids_.begin() + static_cast<std::ptrdiff_t>(owned_);
    return static_cast<std::uint32_t>(std::lower_bound(first, ids_.end(), global) - ids_.begin());
  };
  std::vector<std::size_t> row_offsets{0};
  std::vector<std::uint32_t> row_indices(entries);
  for (std::size_t k = 0; k < count; ++k) row_offsets.push_back(row_offsets.back() + static_cast<std::size_t>(in[rows_at + k]));
  for (std::size_t e = 0; e < entries; ++e) row_indices[e] = local_slot(static_cast<std::uint32_t>(in[entries_at + e]));
  list_.restore(radius, std::move(row_offsets), std::move(row_indices), ids_.size());
  size_pair_arrays();
  halo_sends_.clear();
  halo_receives_.clear();
  const auto halo = static_cast<std::size_t>(next());
  for (std::size_t h = 0; h < halo; ++h) {
    const int to = static_cast<int>(next());
    const auto n = static_cast<std::size_t>(next());
    std::vector<std::uint32_t> particles(n);
    for (std::size_t k = 0; k < n; ++k) particles[k] = static_cast<std::uint32_t>(owned_slot(static_cast<std::size_t>(next())));
    halo_sends_.emplace_back(to, std::move(particles));
  }
  for (std::size_t q = 0; q < ranks; ++q)
    if (!slots[q].empty()) halo_receives_.emplace_back(static_cast<int>(q), std::move(slots[q]));
}

}  // namespace
}  // namespace qflow::particles
