// ranks/team.h without MPI (-DQFLOW_MPI=OFF, or no MPI found): one rank, collectives are the
// identity, and asking for MPI says how to get it.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ranks/team.h"

namespace qflow::ranks {
namespace {

[[noreturn]] void no_mpi() {
  throw std::runtime_error("this qflow was built without MPI: install libopenmpi-dev and openmpi-bin "
                           "(scripts/install-deps.sh) and configure with -DQFLOW_MPI=ON");
}

}  // namespace

bool built_with_mpi() { return false; }

Session::Session(int&, char**&) {
  // Started as one of several ranks, each process would run the whole job and write the same
  // files: refuse instead.
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* size = std::getenv(variable);
    if (size != nullptr && std::string(size) != "1") no_mpi();
  }
}
Session::~Session() = default;

int world_rank() { return 0; }
int world_size() { return 1; }
int ranks_on_this_node() { return 1; }
[[noreturn]] void abort_job(int status) { std::exit(status); }

Team Team::world() { return Team(0, 1); }
std::vector<double> Team::all_gather(const std::vector<double>& local, std::size_t, std::size_t) const { return local; }
std::uint64_t Team::sum(std::uint64_t local) const { return local; }
std::vector<double> Team::gather(const std::vector<double>& local) const { return local; }
std::string Team::broadcast(const std::string& text) const { return text; }
std::vector<double> Team::broadcast(const std::vector<double>& values) const { return values; }
double Team::max(double local) const { return local; }
std::vector<std::vector<double>> Team::all_to_all(const std::vector<std::vector<double>>& to_rank) const {
  return to_rank;
}
void Team::exchange(const std::vector<Parcel>& sends, std::vector<Parcel>&) const {
  if (!sends.empty()) throw std::logic_error("ranks::Team::exchange: one rank has nobody to send to");
}

void send_text(int, int, const std::string&) { no_mpi(); }
std::optional<Message> poll_text() { no_mpi(); }

}  // namespace qflow::ranks
