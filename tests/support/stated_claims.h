#pragma once
// The numbers a page states (a tutorial's Claims table, a README table), read from the page and
// checked against what the code measures now. A claim is a table row that starts with an id in
// backticks and holds one or more "value ± standard error" cells:
//   | `id` | 0.367 ± 0.003 | ... |                       (one value)
//   | `id` | what it is | 0.0059 ± 0.0003 | 0.080 ± 0.002 | 0.18 ± 0.004 |   (a value per column)
// Every such cell of the row is a claim, in column order; other cells are text.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace qflow::testing {

struct Stated {
  double value, error;
  int decimals;  // printed after the point, of the value
};

struct Measured {
  double value, error;
};

// Mean and standard error over independent values (seeds, replicas).
inline Measured over_seeds(const std::vector<double>& x) {
  double mean = 0.0, squares = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  for (double v : x) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / (x.size() - 1.0) / static_cast<double>(x.size()))};
}

// Each claim id of the page with its stated cells, in column order.
inline std::map<std::string, std::vector<Stated>> stated_claims(const std::filesystem::path& page) {
  std::ifstream in(page);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::map<std::string, std::vector<Stated>> out;
  const std::regex row(R"(\n\| `([a-z0-9_.]+)` \|([^\n]*))");
  const std::regex cell(R"(\| (-?[0-9]+\.?([0-9]*)) ± ([0-9.]+) (?=\|))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it) {
    std::string cells(1, '|');
    cells += (*it)[2].str();
    auto& stated = out[(*it)[1]];
    for (auto c = std::sregex_iterator(cells.begin(), cells.end(), cell); c != std::sregex_iterator(); ++c)
      stated.push_back({std::stod((*c)[1]), std::stod((*c)[3]), static_cast<int>((*c)[2].length())});
  }
  return out;
}

// The stated number (column `column` of the row) is the measured one, rounded as the page
// prints it, and its standard error the measured one within half of itself (or a unit of the
// last printed digit).
inline void expect_stated(const std::map<std::string, std::vector<Stated>>& page, const std::string& id, Measured m,
                          std::size_t column = 0) {
  std::printf("claim %-40s [%zu] measured %.6g +- %.3g\n", id.c_str(), column, m.value, m.error);
  const auto found = page.find(id);
  ASSERT_NE(found, page.end()) << "the page states no claim " << id;
  ASSERT_LT(column, found->second.size()) << id << " has no column " << column;
  const Stated& s = found->second[column];
  const double half_unit = 0.5 * std::pow(10.0, -s.decimals);
  EXPECT_LE(std::abs(s.value - m.value), half_unit * (1.0 + 1e-9))
      << id << " [" << column << "]: the page says " << s.value << ", the code gives " << m.value;
  EXPECT_NEAR(s.error, m.error, std::max(0.5 * s.error, half_unit)) << id << " [" << column << "]: standard error";
}

}  // namespace qflow::testing
