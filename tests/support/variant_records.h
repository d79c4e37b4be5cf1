#pragma once
// The records of a comparison with variants (compare.variants) as the tests read them: one
// variant's combined record, and an observable's excess over its exact value in percent.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/run_record.h"
#include "support/stated_claims.h"

namespace qflow::testing {

// The combined record of the variant NAME (its label "NAME/...").
inline const compare::RunRecord& variant_of(const compare::Comparison& c, const std::string& name) {
  for (const auto& r : c.runs)
    if (r.label.rfind(name + "/", 0) == 0) return r;
  ADD_FAILURE() << "no variant " << name;
  return c.runs.front();
}

// 100 (mean / exact - 1) of an observable against the exact value it is judged by (the window's
// average where there is one), with 100 stderr / exact.
inline Measured percent_excess(const compare::RunRecord& r, const std::string& name) {
  const compare::ObservableResult* o = r.observable(name);
  EXPECT_TRUE(o && compare::judged_reference(*o)) << name << " has no exact value";
  if (!o || !compare::judged_reference(*o)) return {NAN, NAN};
  const double exact = *compare::judged_reference(*o);
  return {100.0 * (o->mean / exact - 1.0), 100.0 * o->standard_error / exact};
}

// The integrated autocorrelation times (lambda_H) of these observables in every replica of the
// variant NAME of the comparison written to `directory` (their NAME/.../replica-k/summary.json),
// replica by replica: independent estimates of one correlation time.
inline std::vector<double> replica_tau_ints(const std::filesystem::path& directory, const std::string& name,
                                            const std::vector<std::string>& observables) {
  std::vector<std::filesystem::path> summaries;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(directory / name))
    if (entry.path().filename() == "summary.json" &&
        entry.path().parent_path().filename().string().rfind("replica-", 0) == 0)
      summaries.push_back(entry.path());
  std::sort(summaries.begin(), summaries.end());
  std::vector<double> taus;
  for (const auto& path : summaries) {
    std::ifstream in(path);
    const nlohmann::json summary = nlohmann::json::parse(in);
    for (const std::string& o : observables) taus.push_back(summary["observables"][o]["tau_int"].get<double>());
  }
  EXPECT_FALSE(taus.empty()) << "no replicas of " << name << " in " << directory;
  return taus;
}

}  // namespace qflow::testing
