#pragma once
// Counter-based noise shared by every qflow method (DESIGN.md "Noise").
//
// Every random number in qflow is a pure function of
//     (seed, stream, index, sub_index, step, component)
// computed with the Philox4x32-10 generator (Salmon et al., SC'11; Random123). There is no
// generator state: results are bit-identical for any thread count and loop order, a restart
// continues the same sequence, and two methods fed the same key see the same numbers.
//
// Key layout (one Philox call gives one block of four 32-bit words):
//     Philox key     k = { seed, stream }
//     Philox counter c = { index, sub_index, step mod 2^32, step div 2^32 }
// The four words of one call become four standard normals (two Box-Muller pairs:
// words 0,1 -> components 0,1; words 2,3 -> components 2,3), so one call covers a Wiener
// increment of up to four components (D <= 3 needs one call per dumbbell and step).
//
// Who uses which index (the keying helpers below spell it out):
//   ensemble of independent dumbbells  index = dumbbell,          sub_index = 0
//   CONNFFESSIT (independent per cell)  index = cell,              sub_index = dumbbell
//   Brownian configuration fields       index = field,             sub_index = 0
//                                       (no spatial index: the same increment at every point)
//   SPH, one Q per particle             index = particle,          sub_index = 0
//   SPH, N_d dumbbells per particle     index = particle,          sub_index = dumbbell
// Several draws for one (index, step), as in rejection sampling, use sub_index or step as
// an attempt counter within their own stream.
#include <cstddef>
#include <cstdint>

namespace qflow::polymer::noise {

// The one registry of random streams. A new consumer of random numbers adds its id here;
// ids are never reused, so stored runs stay reproducible.
enum class Stream : std::uint32_t {
  dumbbell_increment = 1,     // Wiener increments dW of the dumbbell SDEs (MODEL.md section 2)
  initial_configuration = 2,  // equilibrium draws of the initial Q
  initial_rejection = 3,      // uniforms of the finite laws' equilibrium rejection sampler
  particle_placement = 4,     // disorder of initial particle positions (SPH)
  thermal_fluctuation = 5,    // SDPD momentum and energy noise (SPH, off by default)
};

struct Key {
  std::uint32_t seed;
  Stream stream;
};

// Which (index, sub_index) a draw uses: the keying of each method, written once. BCF keys a
// configuration field without any spatial index, so its increment is the same at every grid
// point; CONNFFESSIT keys every dumbbell of every cell apart, so cells are independent.
struct Draw {
  std::uint32_t index;
  std::uint32_t sub_index;
};
constexpr Draw ensemble_dumbbell(std::uint32_t dumbbell) { return {dumbbell, 0}; }
constexpr Draw configuration_field(std::uint32_t field) { return {field, 0}; }
constexpr Draw cell_dumbbell(std::uint32_t cell, std::uint32_t dumbbell) { return {cell, dumbbell}; }
constexpr Draw particle_dumbbell(std::uint32_t particle, std::uint32_t dumbbell) {
  return {particle, dumbbell};
}

// The largest number of components one (index, sub_index, step) provides.
inline constexpr int max_components = 4;

// One standard normal N(0, 1): component `component` (0..3, std::invalid_argument
// otherwise) of the block keyed by (key, index, sub_index, step). A pure function, with no
// libm in it: the same bits on every machine and C library.
double standard_normal(Key key, std::uint32_t index, std::uint32_t sub_index, std::uint64_t step,
                       int component);

// One uniform deviate in the open interval (0, 1), from the same block layout (word
// `component` of the block, mapped as (w + 1/2) 2^-32).
double uniform_open01(Key key, std::uint32_t index, std::uint32_t sub_index, std::uint64_t step,
                      int component);

// Bulk form, the one methods call in their inner loops: for i in [0, count) and c in
// [0, components), out[c][i] = standard_normal(key, first_index + i, sub_index, step, c),
// bit for bit. components is 1..4, and indices do not wrap: first_index + count <= 2^32
// (std::invalid_argument otherwise, and for components outside 1..4). The rows out[c] need
// no alignment and may be null when count is 0. Vectorised (AVX-512: about 450M normals/s
// per core for components = 2, best with count a multiple of 16 and in the thousands or
// more); no shared state, so safe to call concurrently on disjoint outputs.
void standard_normals(Key key, std::uint32_t first_index, std::uint32_t sub_index,
                      std::uint64_t step, std::size_t count, int components, double* const* out);

// The raw Philox4x32-10 block for (key, counter), exposed for tests against the published
// known-answer vectors.
struct Block {
  std::uint32_t word[4];
};
Block philox4x32_10(Key key, std::uint32_t index, std::uint32_t sub_index, std::uint64_t step);

}  // namespace qflow::polymer::noise
