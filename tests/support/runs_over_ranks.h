#pragma once
// Runs of `mpirun -n R qflow run` held against the single process's run of the same scene, bit
// for bit: every dataset of result.h5 and the summary's numbers (DESIGN.md "One run over
// ranks"). The fixture of tests/ranks/test_ensembles_over_ranks.cpp and test_sph_over_ranks.cpp.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/hdf5.h"
#include "support/qflow_command.h"

namespace qflow::testing {

namespace fs = std::filesystem;

// Every dataset of an HDF5 file, by its path, read as doubles.
inline std::map<std::string, std::vector<double>> datasets(const fs::path& path) {
  const compare::hdf5::File file(path.string(), compare::hdf5::File::Mode::read);
  const compare::hdf5::Group root = file.root();
  std::vector<std::string> names;
  const auto collect = [](hid_t group, const char* name, const H5L_info_t*, void* out) -> herr_t {
    const hid_t object = H5Oopen(group, name, H5P_DEFAULT);
    if (object < 0) return -1;
    if (H5Iget_type(object) == H5I_DATASET) static_cast<std::vector<std::string>*>(out)->push_back(name);
    H5Oclose(object);
    return 0;
  };
  EXPECT_GE(H5Lvisit(root.id(), H5_INDEX_NAME, H5_ITER_INC, collect, &names), 0) << path;
  std::map<std::string, std::vector<double>> values;
  for (const std::string& name : names) values[name] = root.read_doubles(name);
  return values;
}

inline nlohmann::json summary(const fs::path& folder) {
  std::ifstream in(folder / "summary.json");
  return nlohmann::json::parse(in);
}

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Up to 3 ranks of 2 threads on CI's 2 cores: OpenMP threads that spin while they wait would
// take the cores the other ranks need (ctest sets this too; so does this test, run alone).
inline const std::string passive = "OMP_WAIT_POLICY=PASSIVE";

class RunsOverRanks : public WorkingFolderTest {
 protected:
  // Runs the scene (SCENE --set ...) in one process on `threads` threads into folder "one".
  void run_alone(const std::string& scene, int threads) {
    const Outcome one = run_qflow("run " + scene + " --out one --quiet --threads " + std::to_string(threads), cwd_, passive);
    ASSERT_EQ(one.status, expected_status_) << one.output;
    expected_ = datasets(cwd_ / "one" / "result.h5");
    ASSERT_GT(expected_.size(), 3u);  // series, their references, the state
  }

  // Runs it on `ranks` ranks of `threads` threads each into folder "ranksR", and holds it
  // against the single process's.
  void run_on_ranks(const std::string& scene, int ranks, int threads) {
    const std::string out = "ranks" + std::to_string(ranks);
    const Outcome many = run_qflow_on_ranks(
        ranks, "run " + scene + " --out " + out + " --quiet --threads " + std::to_string(threads), cwd_, passive);
    ASSERT_EQ(many.status, expected_status_) << many.output;
    expect_the_single_process_run(out, ranks);
  }

  // On 2 ranks of 1 thread and on 3 ranks of 2 (oversubscribed), each against the single process's.
  void run_on_two_and_three_ranks(const std::string& scene) {
    run_on_ranks(scene, 2, 1);
    run_on_ranks(scene, 3, 2);
  }

  void expect_the_single_process_run(const std::string& out, int ranks) {
    const auto found = datasets(cwd_ / out / "result.h5");
    ASSERT_EQ(found.size(), expected_.size()) << ranks << " ranks";
    for (const auto& [name, values] : expected_) {
      ASSERT_TRUE(found.count(name)) << name << " missing on " << ranks << " ranks";
      EXPECT_TRUE(same_bits(found.at(name), values)) << name << " differs on " << ranks << " ranks";
    }
    const nlohmann::json one = summary(cwd_ / "one"), many = summary(cwd_ / out);
    for (const char* key : {"status", "failure", "observables", "groups"}) EXPECT_EQ(many[key], one[key]) << key;
    EXPECT_EQ(many["cost"]["steps"], one["cost"]["steps"]);
    EXPECT_EQ(many["cost"]["ranks"], ranks);
    EXPECT_EQ(one["cost"]["ranks"], 1);
    EXPECT_FALSE(fs::exists(cwd_ / out / "result.h5.partial"));
  }

  std::map<std::string, std::vector<double>> expected_;
  int expected_status_ = 0;
};

}  // namespace qflow::testing
