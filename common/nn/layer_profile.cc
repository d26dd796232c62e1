#include "common/nn/layer_profile.h"

#include <atomic>
#include <unordered_map>

namespace cfsnav::nn {
namespace {

std::atomic<bool> enabled{false};

struct Table {
  std::vector<LayerProfile::Row> rows;
  std::unordered_map<std::string, std::size_t> index;  // weight name -> row
};

Table& ThisThread() {
  thread_local Table table;
  return table;
}

}  // namespace

void LayerProfile::Enable(bool on) { enabled.store(on, std::memory_order_relaxed); }

std::vector<LayerProfile::Row> LayerProfile::Take() {
  Table& t = ThisThread();
  std::vector<Row> out = std::move(t.rows);
  t.rows.clear();
  t.index.clear();
  return out;
}

LayerProfile::Scope::Scope(const std::string& weight_name, Pass pass) : pass_(pass) {
  if (!enabled.load(std::memory_order_relaxed)) return;
  name_ = &weight_name;
  start_ = std::chrono::steady_clock::now();
}

LayerProfile::Scope::~Scope() {
  if (name_ == nullptr) return;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  Table& t = ThisThread();
  auto [it, added] = t.index.emplace(*name_, t.rows.size());
  if (added) {
    constexpr std::string_view kSuffix = ".weight";
    std::string layer = *name_;
    if (layer.ends_with(kSuffix)) layer.resize(layer.size() - kSuffix.size());
    t.rows.push_back(Row{.layer = std::move(layer)});
  }
  Row& row = t.rows[it->second];
  row.seconds[pass_] += seconds;
  ++row.calls[pass_];
}

}  // namespace cfsnav::nn
