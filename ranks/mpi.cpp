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

std::vector<double> Team::broadcast(const std::vector<double>& values) const {
  if (size_ == 1) return values;
  std::uint64_t length = leader() ? values.size() : 0;
  check(MPI_Bcast(&length, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::vector<double> shared = leader() ? values : std::vector<double>(length);
  check(MPI_Bcast(shared.data(), mpi_count(length, "ranks::Team::broadcast"), MPI_DOUBLE, 0, MPI_COMM_WORLD),
        "MPI_Bcast");
  return shared;
}

double Team::max(double local) const {
  if (size_ == 1) return local;
  double largest = local;
  check(MPI_Allreduce(&local, &largest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
  return largest;
}

std::vector<std::vector<double>> Team::all_to_all(const std::vector<std::vector<double>>& to_rank) const {
  if (size_ == 1) return to_rank;
  const std::size_t n = static_cast<std::size_t>(size_);
  if (to_rank.size() != n) throw std::logic_error("ranks::Team::all_to_all: one vector per rank is needed");
  std::vector<int> send_counts(n), send_offsets(n), receive_counts(n), receive_offsets(n);
  std::vector<double> sent;
  for (std::size_t r = 0; r < n; ++r) {
    send_counts[r] = mpi_count(to_rank[r].size(), "ranks::Team::all_to_all");
    send_offsets[r] = mpi_count(sent.size(), "ranks::Team::all_to_all");
    sent.insert(sent.end(), to_rank[r].begin(), to_rank[r].end());
  }
  check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Alltoall");
  std::size_t total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    receive_offsets[r] = mpi_count(total, "ranks::Team::all_to_all");
    total += static_cast<std::size_t>(receive_counts[r]);
  }
  std::vector<double> received(total);
  check(MPI_Alltoallv(sent.data(), send_counts.data(), send_offsets.data(), MPI_DOUBLE, received.data(),
                      receive_counts.data(), receive_offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD),
        "MPI_Alltoallv");
  std::vector<std::vector<double>> from_rank(n);
  for (std::size_t r = 0; r < n; ++r)
    from_rank[r].assign(received.begin() + receive_offsets[r],
                        received.begin() + receive_offsets[r] + receive_counts[r]);
  return from_rank;
}

void Team::exchange(const std::vector<Parcel>& sends, std::vector<Parcel>& receives) const {
  constexpr int halo_tag = 7;
  std::vector<MPI_Request> requests(sends.size() + receives.size());
  std::size_t k = 0;
  for (Parcel& r : receives)
    check(MPI_Irecv(r.values.data(), mpi_count(r.values.size(), "ranks::Team::exchange"), MPI_DOUBLE, r.rank,
                    halo_tag, MPI_COMM_WORLD, &requests[k++]),
          "MPI_Irecv");
  for (const Parcel& s : sends)
    check(MPI_Isend(s.values.data(), mpi_count(s.values.size(), "ranks::Team::exchange"), MPI_DOUBLE, s.rank,
                    halo_tag, MPI_COMM_WORLD, &requests[k++]),
          "MPI_Isend");
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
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
