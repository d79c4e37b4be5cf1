#pragma once
// The MPI ranks of one job (DESIGN.md "Over MPI ranks"). qflow uses them two ways: a
// comparison hands whole runs to ranks (compare/rank_scheduler.h), and one run of a method
// whose cost is its ensemble splits the ensemble over them (Team). Built without MPI
// (-DQFLOW_MPI=OFF), or started without a launcher, there is one rank and every call here is
// a local no-op: the code that uses a Team does not change.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace qflow::ranks {

// Whether this executable was built with MPI.
bool built_with_mpi();

// MPI for the life of the process: initialised (MPI_THREAD_FUNNELED: only the main thread
// calls MPI) when the process was started by an MPI launcher (mpirun, mpiexec, srun), left
// alone otherwise, so that a plain `qflow run` never touches MPI. The world communicator's
// errors return (MPI_ERRORS_RETURN) instead of aborting, so that qflow can say what failed.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

// True when the environment shows an MPI launcher started this process.
bool launched_by_mpi();

// This process's rank in the world and the number of ranks (0 and 1 without a launcher).
int world_rank();
int world_size();

// The ranks of the job on this machine (this one included): they share its cores.
int ranks_on_this_node();

// Ends every rank of the job with this status (MPI_Abort), after the caller said why.
[[noreturn]] void abort_job(int status);

// The contiguous share [first, last) of `items` items (blocks, fields) that rank `rank` of
// `ranks` owns: the first items % ranks ranks own one more, and rank r's share follows rank
// r - 1's, so the shares tile the items in order.
std::pair<std::size_t, std::size_t> share_of(std::size_t items, int rank, int ranks);

// The ranks one run is split over: the world for `mpirun -n R qflow run`, this process alone
// inside a comparison (each run on one rank) and without MPI.
class Team {
 public:
  static Team alone();  // this process only: every collective is the identity
  static Team world();  // every rank of the job

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool leader() const { return rank_ == 0; }  // the rank that writes the run's files

  // The share of `items` items this rank owns (share_of below).
  std::pair<std::size_t, std::size_t> share(std::size_t items) const { return share_of(items, rank_, size_); }

  // Every rank's `local` values concatenated in rank order, on every rank. The counts of each
  // rank are its share of `items` times `per_item`, so nothing else is exchanged.
  std::vector<double> all_gather(const std::vector<double>& local, std::size_t items, std::size_t per_item) const;

  // The sum over ranks of one count, on every rank.
  std::uint64_t sum(std::uint64_t local) const;

  // Every rank's `local` values concatenated in rank order, on the leader; the other ranks get
  // none. Each rank gives as many values as it holds (its rows of a final state or checkpoint,
  // which only the leader writes).
  std::vector<double> gather(const std::vector<double>& local) const;

  // The leader's `text` on every rank (what the other ranks pass is ignored).
  std::string broadcast(const std::string& text) const;
  // The leader's `values` on every rank (what the other ranks pass is ignored).
  std::vector<double> broadcast(const std::vector<double>& values) const;

  // The largest of every rank's `local`, on every rank (exact: a maximum has no round-off).
  double max(double local) const;

  // Every rank sends to_rank[r] to rank r (any length, empty included) and gets back what each
  // rank sent it: from_rank[r] (this rank's own to_rank[rank()] passes through). The one
  // exchange whose sizes nobody knows beforehand: particles migrating between the bricks of a
  // decomposed fluid, the ghosts pushed at a rebuild (particles/fluid/decomposition.h).
  std::vector<std::vector<double>> all_to_all(const std::vector<std::vector<double>>& to_rank) const;

  // Values for one other rank, or from one: a halo's message.
  struct Parcel {
    int rank = 0;
    std::vector<double> values;
  };
  // Point to point with sizes both sides know: every send goes to its rank, every receive is
  // filled from its rank to the size it has (non-blocking, all in flight at once). Pairs of
  // ranks exchange at most one parcel each way per call.
  void exchange(const std::vector<Parcel>& sends, std::vector<Parcel>& receives) const;

 private:
  Team(int rank, int size) : rank_(rank), size_(size) {}
  int rank_ = 0, size_ = 1;
};

// Point-to-point text messages between the ranks of the world, for the comparison's scheduler.
struct Message {
  int source = 0;
  int tag = 0;
  std::string text;
};
void send_text(int destination, int tag, const std::string& text);
// A message waiting for this rank (from any rank, any tag), or nullopt: never blocks.
std::optional<Message> poll_text();

}  // namespace qflow::ranks
