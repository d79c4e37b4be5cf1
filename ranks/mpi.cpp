// ranks/team.h over MPI (built with -DQFLOW_MPI=ON and an MPI found).
#include <mpi.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "ranks/team.h"

namespace qflow::ranks {
namespace {

bool initialised_here = false;

// Throws with MPI's own words when a call did not succeed (the world's errors return).
void check(int status, const char* call) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(status, text, &length);
  throw std::runtime_error(std::string("MPI: ") + call + " failed on rank " + std::to_string(world_rank()) + ": " +
                           std::string(text, static_cast<std::size_t>(length)));
}

// A count or offset as MPI takes it (an int), or an error saying which call it was too large for.
int mpi_count(std::size_t values, const char* call) {
  if (values > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error(std::string(call) + ": " + std::to_string(values) + " values exceed MPI's int counts");
  return static_cast<int>(values);
}

bool active() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised && !finalised;
}

}  // namespace

bool built_with_mpi() { return true; }

Session::Session(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI: MPI_Init_thread failed");
  initialised_here = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  if (provided < MPI_THREAD_FUNNELED)
    throw std::runtime_error("MPI: the library does not allow OpenMP threads beside MPI (MPI_THREAD_FUNNELED)");
}

Session::~Session() {
  if (initialised_here && active()) MPI_Finalize();
}

int world_rank() {
  if (!active()) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int world_size() {
  if (!active()) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

int ranks_on_this_node() {
  if (!active()) return 1;
  MPI_Comm node;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node), "MPI_Comm_split_type");
  int size = 1;
  MPI_Comm_size(node, &size);
  MPI_Comm_free(&node);
  return size;
}

void abort_job(int status) {
  if (active()) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

Team Team::world() { return Team(world_rank(), world_size()); }

std::vector<double> Team::all_gather(const std::vector<double>& local, std::size_t items, std::size_t per_item) const {
  if (size_ == 1) return local;
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) {
    const auto [first, last] = share_of(items, r, size_);
    counts[static_cast<std::size_t>(r)] = mpi_count((last - first) * per_item, "ranks::Team::all_gather");
    offsets[static_cast<std::size_t>(r)] = mpi_count(total, "ranks::Team::all_gather");
    total += (last - first) * per_item;
  }
  if (local.size() != static_cast<std::size_t>(counts[static_cast<std::size_t>(rank_)]))
    throw std::logic_error("ranks::Team::all_gather: this rank's values do not match its share");
  std::vector<double> all(total);
  check(MPI_Allgatherv(local.data(), counts[static_cast<std::size_t>(rank_)], MPI_DOUBLE, all.data(), counts.data(),
                       offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  return all;
}

std::uint64_t Team::sum(std::uint64_t local) const {
  if (size_ == 1) return local;
  std::uint64_t total = 0;
  check(MPI_Allreduce(&local, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
  return total;
}

std::vector<double> Team::gather(const std::vector<double>& local) const {
  if (size_ == 1) return local;
  const int count = mpi_count(local.size(), "ranks::Team::gather");
  std::vector<int> counts(leader() ? static_cast<std::size_t>(size_) : 0);
  check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<int> offsets(counts.size());
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = mpi_count(total, "ranks::Team::gather");
    total += static_cast<std::size_t>(counts[r]);
  }
  std::vector<double> all(total);
  check(MPI_Gatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  return all;
}

std::string Team::broadcast(const std::string& text) const {
  if (size_ == 1) return text;
  int length = leader() ? mpi_count(text.size(), "ranks::Team::broadcast") : 0;
  check(MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string shared = leader() ? text : std::string(static_cast<std::size_t>(length), '\0');
  check(MPI_Bcast(shared.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return shared;
}

void send_text(int destination, int tag, const std::string& text) {
  check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, destination, tag, MPI_COMM_WORLD), "MPI_Send");
}

std::optional<Message> poll_text() {
  int waiting = 0;
  MPI_Status status;
  check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status), "MPI_Iprobe");
  if (!waiting) return std::nullopt;
  int length = 0;
  check(MPI_Get_count(&status, MPI_CHAR, &length), "MPI_Get_count");
  Message message{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(length), '\0')};
  check(MPI_Recv(message.text.data(), length, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  return message;
}

}  // namespace qflow::ranks
