#include "compare/methods/sph_checkpoint.h"

namespace qflow::compare {

using particles::FluidParticles;

void write_fluid_checkpoint(const hdf5::Group& group, const FluidParticles& fluid) {
  const particles::FluidCheckpoint c = fluid.checkpoint();
  const hdf5::Group arrays = group.group("arrays");
  for (const auto& [name, values] : c.arrays) arrays.write(name, values);
  group.attribute("step", static_cast<std::int64_t>(c.steps));
  group.attribute("list_builds", static_cast<std::int64_t>(c.list_builds));
  group.attribute("lees_edwards_offset", c.offset);
  group.attribute("time_since_list_build", c.time_since_build);
  group.attribute("list_radius", c.list_radius);
}

void restore_fluid_checkpoint(const hdf5::Group& group, FluidParticles& fluid) {
  particles::FluidCheckpoint c;
  const hdf5::Group arrays = group.open("arrays");
  for (const auto& [name, unused] : fluid.checkpoint().arrays) c.arrays[name] = arrays.read_doubles(name);
  c.steps = static_cast<std::uint64_t>(group.read_int64_attribute("step"));
  c.list_builds = static_cast<std::uint64_t>(group.read_int64_attribute("list_builds"));
  c.offset = group.read_double_attribute("lees_edwards_offset");
  c.time_since_build = group.read_double_attribute("time_since_list_build");
  c.list_radius = group.read_double_attribute("list_radius");
  fluid.restore(c);
}

}  // namespace qflow::compare
