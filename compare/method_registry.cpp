#include "compare/method.h"

#include <cmath>
#include <stdexcept>

#include "compare/methods/couette_methods.h"
#include "compare/methods/ensemble_method.h"
#include "compare/methods/sph_method.h"
#include "compare/methods/sph_parameters.h"

namespace qflow::compare {
namespace {

// The estimated work of a step (MethodInfo::estimated_work), from bench/: a dumbbell step of
// the ensemble is the unit; an SPH particle step in 2D costs about 85 of them plus 1.3 per
// dumbbell it carries, three times that in 3D and 2.2 times with the summed density; a grid
// cell of the continuum solver about 50.
double ensemble_work(const Scene& scene) { return static_cast<double>(scene.polymer.dumbbells); }

double sph_work(const Scene& scene) {
  // Between walls: the lattice of the gap's rows and the walls' (particles/walls.h), in each of
  // the flow's independent realisations.
  double particles = static_cast<double>(scene.sph.particles);
  if (scene.flow.type == FlowType::startup_couette)
    particles = std::pow(static_cast<double>(sph_startup_couette(scene).per_side()), scene.dimension) *
                static_cast<double>(scene.couette.realisations);
  const double per_particle = (85.0 + 1.3 * static_cast<double>(scene.polymer.dumbbells)) *
                              (scene.dimension == 3 ? 3.0 : 1.0) * (scene.sph.density == SphDensity::summed ? 2.2 : 1.0);
  return particles * per_particle;
}

double continuum_work(const Scene& scene) {
  return 50.0 * (scene.flow.type == FlowType::startup_couette ? static_cast<double>(scene.couette.cells) : 1.0);
}

double grid_dumbbell_work(const Scene& scene) {
  return static_cast<double>(scene.polymer.dumbbells * scene.couette.cells * scene.couette.realisations);
}

}  // namespace

MethodInfo::Builder on_one_rank(const std::string& method, const std::string& why,
                                std::function<std::unique_ptr<Method>(const Scene&)> build) {
  return [method, why, build = std::move(build)](const Scene& scene, const ranks::Team& team) {
    if (team.size() > 1) {
      throw SceneError("scene key 'method' = \"" + method + "\": " + why + ", and this run is on " +
                       std::to_string(team.size()) + " ranks: run it on one rank, or let `mpirun -n R qflow compare` " +
                       "spread whole runs over ranks");
    }
    return build(scene);
  };
}

// The built-in methods, then those added by register_method.
static std::vector<MethodInfo>& method_list() {
  static std::vector<MethodInfo> methods = {
      {"ensemble", "independent dumbbells in an imposed homogeneous velocity gradient", false, 10000,
       make_ensemble_method, ensemble_work},
      {"sph", "SPH fluid particles with one Q or N_d dumbbells each (the seed paper's model)", false, 1,
       make_sph_method, sph_work},
      {"continuum", "Oldroyd-B / FENE-P conformation tensor: on a grid (start-up Couette flow) or one cell (homogeneous flows)", true, 10000,
       on_one_rank("continuum", "the continuum method is deterministic and cheap: it does not split over ranks",
                   make_continuum_method), continuum_work},
      {"bcf", "Brownian configuration fields on a grid (start-up Couette flow)", false, 10000,
       make_bcf_method, grid_dumbbell_work},
      {"connffessit", "independent dumbbells in every grid cell (start-up Couette flow)", false, 10000,
       make_connffessit_method, grid_dumbbell_work},
  };
  return methods;
}

const std::vector<MethodInfo>& registered_methods() { return method_list(); }

void register_method(MethodInfo method) {
  if (method.name.empty() || !method.make || !method.estimated_work)
    throw std::invalid_argument("register_method: a method needs a name, a builder (make) and an estimated_work");
  for (const auto& registered : method_list())
    if (registered.name == method.name)
      throw std::invalid_argument("register_method: a method named '" + method.name + "' is registered already");
  method_list().push_back(std::move(method));
}

const MethodInfo& find_method(const std::string& name) {
  for (const auto& method : registered_methods())
    if (method.name == name) return method;
  std::string names;
  for (const auto& method : registered_methods()) names += (names.empty() ? "" : ", ") + method.name;
  throw SceneError("unknown method '" + name + "' (registered: " + names + ")");
}

}  // namespace qflow::compare
