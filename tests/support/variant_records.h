#pragma once
// The records of a comparison with variants (compare.variants) as the tests read them: one
// variant's combined record, and an observable's excess over its exact value in percent.
#include <gtest/gtest.h>

#include <string>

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

}  // namespace qflow::testing
