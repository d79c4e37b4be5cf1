#pragma once
// The fluid's per-particle state as one table (for_each_array): each array's name, which term
// sets carry it, its length and first value, and whether a checkpoint holds it. The sizing of
// the arrays, the names of a checkpoint's arrays, state_bytes and the memory estimate that
// compare/ checks before it builds a fluid (estimated_state_bytes, fluid.h) all come from it.
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "particles/fluid/particles_of.h"

namespace qflow::particles {

// An array's length: one value per particle, per particle and dumbbell (Q), or per entry of
// the neighbour list (the thermal model's pairs inside r_c, sized with the list:
// size_pair_arrays in fluid/density.h).
enum class Length { particles, dumbbells, list_entries };

// How a checkpoint names an array's components: "density"; "position_x", "position_y", ...;
// "velocity_gradient_0", "velocity_gradient_1", ...
enum class Components { one, axes, numbered };

struct ArrayRow {
  const char* name;
  Components components;
  Carrier carrier;
  Length length;
  double initial;
  bool checkpointed;
};

namespace {

// The component arrays of a table row's member: the vector itself or each vector of an array.
template <class Array>
struct ComponentsOf {
  static constexpr int count = 1;
  using Element = typename Array::value_type;
  template <class A>
  static auto& get(A& array, int) { return array; }
};
template <class T, std::size_t N>
struct ComponentsOf<std::array<std::vector<T>, N>> {
  static constexpr int count = N;
  using Element = T;
  template <class A>
  static auto& get(A& array, int c) { return array[c]; }
};

template <class Member>
using Row = ComponentsOf<std::remove_cvref_t<Member>>;

std::string component_name(const ArrayRow& row, int c) {
  const char* axis[] = {"x", "y", "z"};
  if (row.components == Components::one) return row.name;
  return std::string(row.name) + "_" + (row.components == Components::axes ? std::string(axis[c]) : std::to_string(c));
}

// The list entries of a fluid's particles: each holds the others within the list radius R,
// m V_ball(R) of them (density m in the box of volume 1).
double expected_list_entries(const FluidParticleParameters& p) {
  const double radius = p.list_radius(), m = static_cast<double>(p.particles());
  const double ball = p.dimension == 2 ? M_PI * radius * radius : 4.0 / 3.0 * M_PI * radius * radius * radius;
  return m * m * ball;
}

template <int D, class Terms>
template <class Visit>
void FluidParticlesOf<D, Terms>::for_each_array(Visit&& visit) {
  using F = FluidParticlesOf;
  using enum Components;
  using enum Carrier;
  using enum Length;
  auto row = [&](ArrayRow r, auto member) {
    if (carries<Terms>(r.carrier)) visit(r, member);
  };
  //    name                     components  carried by  length        initial  checkpointed
  row({"position",               axes,       every,      particles,    0.0,     true},  &F::r_);
  row({"velocity",               axes,       every,      particles,    0.0,     true},  &F::v_);
  row({"acceleration",           axes,       every,      particles,    0.0,     true},  &F::accel_);
  row({"displacement",           axes,       every,      particles,    0.0,     true},  &F::displacement_);
  row({"q",                      axes,       every,      dumbbells,    0.0,     true},  &F::q_);
  row({"density",                one,        every,      particles,    0.0,     true},  &F::rho_);
  row({"density_rate",           one,        every,      particles,    0.0,     true},  &F::drho_);
  row({"volume",                 one,        every,      particles,    0.0,     true},  &F::volume_);
  row({"velocity_gradient",      numbered,   every,      particles,    0.0,     true},  &F::grad_);
  row({"scaled_stress",          numbered,   every,      particles,    0.0,     true},  &F::scaled_stress_);
  row({"artificial_stress",      numbered,   artificial_stress, particles, 0.0, true}, &F::artificial_stress_);
  row({"temperature",            one,        thermal,    particles,    1.0,     true},  &F::temperature_);
  row({"heating_rate",           one,        thermal,    particles,    0.0,     true},  &F::heat_);
  row({"released",               one,        thermal,    particles,    0.0,     false}, &F::released_);
  row({"scaled_pressure",        one,        thermal,    particles,    0.0,     true},  &F::scaled_pressure_);
  row({"spring_power",           one,        thermal,    particles,    0.0,     true},  &F::spring_power_);
  row({"nonconservative_force",  axes,       thermal,    particles,    0.0,     true},  &F::nonconservative_force_);
  row({"dumbbell_number",        one,        thermal,    particles,    1.0,     true},  &F::number_);
  row({"dumbbell_number_rate",   one,        diffusing,  particles,    0.0,     true},  &F::number_rate_);
  row({"exchange_potential",     one,        diffusing,  particles,    0.0,     false}, &F::exchange_potential_);
  row({"theta_n",                one,        diffusing,  particles,    0.0,     false}, &F::theta_n_);
  row({"in_range",               one,        thermal,    list_entries, 0.0,     false}, &F::in_range_);
  row({"in_range_count",         one,        thermal,    particles,    0.0,     false}, &F::in_range_count_);
  row({"in_range_gradient",      one,        thermal,    list_entries, 0.0,     false}, &F::in_range_gradient_);
}

// Every array of a length per particle, at its first value (the list's rows: size_pair_arrays).
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::size_arrays() {
  const std::size_t m = particles(), nd = parameters_.dumbbells;
  for_each_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(this->*member)>;
    if (row.length == Length::list_entries) return;
    for (int c = 0; c < R::count; ++c)
      R::get(this->*member, c).assign(row.length == Length::dumbbells ? m * nd : m,
                                      static_cast<typename R::Element>(row.initial));
  });
}

template <int D, class Terms>
inline std::size_t FluidParticlesOf<D, Terms>::state_bytes() const {
  std::size_t bytes = list_.bytes();
  for_each_array([&](const ArrayRow&, auto member) {
    using R = Row<decltype(this->*member)>;
    for (int c = 0; c < R::count; ++c) bytes += R::get(this->*member, c).capacity() * sizeof(typename R::Element);
  });
  return bytes;
}

// As state_bytes, from the table's lengths and the expected list: its entries (4 bytes each;
// the thermal model's rows of pairs an eighth more, size_pair_arrays), its row offsets and its
// cells.
template <int D, class Terms>
inline std::size_t FluidParticlesOf<D, Terms>::estimated_bytes(const FluidParticleParameters& p) {
  const double m = static_cast<double>(p.particles()), nd = static_cast<double>(p.dumbbells);
  const double entries = expected_list_entries(p);
  Box box;
  box.length = 1.0;
  const double cells = std::pow(NeighbourList<D>::cells_per_side(box, p.list_radius()), D);
  double bytes = entries * sizeof(std::uint32_t) + (m + 1.0) * sizeof(std::size_t) + (cells + 1.0 + 2.0 * m) * sizeof(std::uint32_t);
  for_each_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(std::declval<FluidParticlesOf&>().*member)>;
    const double length = row.length == Length::particles ? m : row.length == Length::dumbbells ? m * nd : entries * 9.0 / 8.0;
    bytes += R::count * length * sizeof(typename R::Element);
  });
  return static_cast<std::size_t>(bytes);
}

template <int D, class Terms>
inline FluidCheckpoint FluidParticlesOf<D, Terms>::checkpoint() const {
  FluidCheckpoint c;
  for_each_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(this->*member)>;
    if constexpr (std::is_same_v<typename R::Element, double>)
      if (row.checkpointed)
        for (int k = 0; k < R::count; ++k) c.arrays[component_name(row, k)] = R::get(this->*member, k);
  });
  c.arrays["wall_force"] = walls_.forces();
  const auto& offsets = list_.row_offsets();
  const auto& indices = list_.row_indices();
  c.arrays["list_offsets"].assign(offsets.begin(), offsets.end());  // below 2^53: exact in double
  c.arrays["list_indices"].assign(indices.begin(), indices.end());
  c.steps = steps_taken_;
  c.list_builds = list_builds_;
  c.offset = box_.offset;
  c.time_since_build = time_since_build_;
  c.list_radius = list_.radius();
  return c;
}

// The arrays of a checkpoint (and with_list, its neighbour list's rows); the counters are
// restore()'s.
template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::restore_state(const FluidCheckpoint& c, bool with_list) {
  auto array = [&](const std::string& name, std::size_t length) -> const std::vector<double>& {
    const auto found = c.arrays.find(name);
    if (found == c.arrays.end()) throw std::invalid_argument("checkpoint: no array '" + name + "'");
    if (length > 0 && found->second.size() != length) {
      throw std::invalid_argument("checkpoint: array '" + name + "' has " + std::to_string(found->second.size()) +
                                  " values, the fluid needs " + std::to_string(length));
    }
    return found->second;
  };
  for_each_array([&](const ArrayRow& row, auto member) {
    using R = Row<decltype(this->*member)>;
    if constexpr (std::is_same_v<typename R::Element, double>)
      if (row.checkpointed)
        for (int k = 0; k < R::count; ++k) {
          std::vector<double>& target = R::get(this->*member, k);
          target = array(component_name(row, k), target.size());
        }
  });
  walls_.forces() = array("wall_force", walls_.forces().size());
  if (!with_list) return;
  const auto& offsets = array("list_offsets", particles() + 1);
  const auto& indices = array("list_indices", 0);
  list_.restore(c.list_radius, std::vector<std::size_t>(offsets.begin(), offsets.end()),
                std::vector<std::uint32_t>(indices.begin(), indices.end()));
  size_pair_arrays();
}

template <int D, class Terms>
inline void FluidParticlesOf<D, Terms>::restore(const FluidCheckpoint& c) {
  restore_state(c, true);
  steps_taken_ = c.steps;
  list_builds_ = c.list_builds;
  box_.offset = c.offset;
  time_since_build_ = c.time_since_build;
  elapsed_since_pass_ = 0.5 * parameters_.dt;  // between steps: the half kick after the pass is done
}

}  // namespace
}  // namespace qflow::particles
