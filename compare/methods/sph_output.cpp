#include "compare/methods/sph_output.h"

#include <string>

namespace qflow::compare {
namespace {

using particles::FluidParticles;

bool thermal(const FluidParticles& fluid) {
  return fluid.parameters().thermal.energy == particles::EnergyEquation::ideal_gas;
}

// The thermal model's per-particle state (particles/fluid.h): theta_i in T0, S_i of Eq. 4/44
// in rho0 v0^2 L0^D / T0, E_i in rho0 v0^2 L0^D, N_i relative to the mean.
void write_thermal_fields(const hdf5::Group& group, const FluidParticles& fluid) {
  const std::size_t m = fluid.particles();
  std::vector<double> theta(m), entropy(m), energy(m), number(m);
  for (std::size_t i = 0; i < m; ++i) {
    theta[i] = fluid.temperature(i);
    entropy[i] = fluid.entropy(i);
    energy[i] = fluid.internal_energy(i);
    number[i] = fluid.dumbbell_number(i);
  }
  group.write("temperature", theta);
  group.write("entropy", entropy);
  group.write("internal_energy", energy);
  group.write("dumbbell_number", number);
}

}  // namespace

void write_particles(const hdf5::Group& group, const FluidParticles& fluid) {
  const std::size_t m = fluid.particles(), nd = fluid.parameters().dumbbells;
  const int d = fluid.parameters().dimension;
  std::vector<double> r(m * d), v(m * d), rho(m), q(m * nd * d);
  for (std::size_t i = 0; i < m; ++i) {
    rho[i] = fluid.density(i);
    for (int a = 0; a < d; ++a) {
      r[i * d + a] = fluid.position(i, a);
      v[i * d + a] = fluid.velocity(i, a);
    }
    for (std::size_t k = 0; k < nd; ++k)
      for (int a = 0; a < d; ++a) q[(i * nd + k) * d + a] = fluid.elongation(i, k, a);
  }
  group.write("position", r, m, d);
  group.write("velocity", v, m, d);
  group.write("density", rho);
  group.write("q", q, m * nd, d);
  if (thermal(fluid)) write_thermal_fields(group, fluid);
  group.attribute("units", std::string("reduced: position in L0, velocity in L0/lambda_H, density in rho0"));
  group.attribute("q_units", std::string("sqrt(kT/H), row (particle * dumbbells + dumbbell); multiply by C2 for L0"));
  group.attribute("lees_edwards_offset", fluid.box().offset);
  group.attribute("step", static_cast<std::int64_t>(fluid.steps_taken()));
  group.attribute("time", fluid.time());
}

void write_particle_snapshot(const hdf5::Group& group, const FluidParticles& fluid) {
  write_particles(group, fluid);
  const std::size_t m = fluid.particles(), nd = fluid.parameters().dumbbells;
  const int d = fluid.parameters().dimension;
  const std::string points = std::to_string(m);
  auto item = [&](const std::string& name, int columns) {  // an m x columns dataset (m for 1)
    std::string shape = points;
    if (columns > 1) shape += ' ' + std::to_string(columns);
    return "<DataItem Dimensions=\"" + shape + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" +
           "@FILE@:@GROUP@/" + name + "</DataItem>";
  };
  auto attribute = [&](const std::string& name, const std::string& type, int columns) {
    return "<Attribute Name=\"" + name + "\" AttributeType=\"" + type + "\" Center=\"Node\">" +
           item(name, columns) + "</Attribute>";
  };
  std::string grid = "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + points +
                     "\" NodesPerElement=\"1\"/>" +
                     "<Geometry GeometryType=\"" + (d == 2 ? "XY" : "XYZ") + "\">" + item("position", d) +
                     "</Geometry>" + attribute("velocity", "Vector", d) + attribute("density", "Scalar", 1);
  if (nd == 1) grid += attribute("q", "Vector", d);  // one Q per particle (Model B)
  if (thermal(fluid))
    for (const char* name : {"temperature", "entropy", "internal_energy", "dumbbell_number"})
      grid += attribute(name, "Scalar", 1);
  group.attribute("xdmf_grid", grid);
}

void write_scatters(const hdf5::Group& group, const std::vector<Scatter>& scatters) {
  if (scatters.empty()) return;
  const hdf5::Group out = group.group("q_scatter");
  std::vector<double> time, qx, qy;
  for (const auto& s : scatters) {
    time.push_back(s.time);
    qx.insert(qx.end(), s.x.begin(), s.x.end());
    qy.insert(qy.end(), s.y.begin(), s.y.end());
  }
  const std::size_t points = scatters.front().x.size();
  out.write("time", time);
  out.write("q_x", qx, scatters.size(), points);
  out.write("q_y", qy, scatters.size(), points);
  out.attribute("units", std::string("Q in sqrt(kT/H), one row per time, one column per particle * dumbbells + "
                                     "dumbbell; multiply by C2 for L0"));
}

std::vector<Scatter> read_scatters(const hdf5::Group& group,
                                   const std::function<std::vector<double>(double)>& covariance) {
  std::vector<Scatter> scatters;
  const hdf5::Group in = group.open("q_scatter");
  const std::vector<double> time = in.read_doubles("time"), qx = in.read_doubles("q_x"), qy = in.read_doubles("q_y");
  const std::size_t points = qx.size() / time.size();
  for (std::size_t n = 0; n < time.size(); ++n) {
    const auto row = static_cast<std::ptrdiff_t>(n * points), end = row + static_cast<std::ptrdiff_t>(points);
    scatters.push_back({"q", time[n], {qx.begin() + row, qx.begin() + end}, {qy.begin() + row, qy.begin() + end},
                        covariance(time[n])});
  }
  return scatters;
}

}  // namespace qflow::compare
