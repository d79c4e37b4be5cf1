#pragma once
// A method's observables, each registered once: its name (as summary.json and the series carry
// it), its value from the method's sample of its state, and its exact value where one is known.
// The names Method::observable_names() gives, the values observe() fills and the references
// all come from this one list, in the order of registration, so they cannot fall out of step.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace qflow::compare {

template <class Sample>
class ObservableList {
 public:
  using Value = std::function<double(const Sample&)>;
  // The exact value in the steady state (t = nullopt) or along the run at time t; nullopt where
  // none is known. An empty Reference: never known.
  using Reference = std::function<std::optional<double>(std::optional<double> t)>;

  void add(std::string name, Value value, Reference reference = nullptr) {
    names_.push_back(std::move(name));
    entries_.push_back({std::move(value), std::move(reference)});
  }

  const std::vector<std::string>& names() const { return names_; }

  std::vector<double> values(const Sample& sample) const {
    std::vector<double> out;
    out.reserve(entries_.size());
    for (const Entry& e : entries_) out.push_back(e.value(sample));
    return out;
  }

  std::optional<double> reference(std::size_t k, std::optional<double> t) const {
    const Reference& r = entries_.at(k).reference;
    return r ? r(t) : std::nullopt;
  }

 private:
  struct Entry {
    Value value;
    Reference reference;
  };
  std::vector<std::string> names_;  // entry k's name at k, added with it
  std::vector<Entry> entries_;
};

}  // namespace qflow::compare
