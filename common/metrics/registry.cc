#include "common/metrics/registry.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cfsnav::metrics {
namespace {

std::string Number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char b[32];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

// Label values escaped as the text format wants: backslash, double quote, newline.
std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

std::string LabelText(const Labels& labels, const std::string& extra = "") {
  if (labels.empty() && extra.empty()) return "";
  std::string out = "{";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    out += (i ? "," : "") + labels[i].first + "=\"" + Escape(labels[i].second) + "\"";
  }
  if (!extra.empty()) out += (labels.empty() ? "" : ",") + extra;
  return out + "}";
}

template <typename T>
std::atomic<T>& AddTo(std::atomic<T>& a, T v) {
  T old = a.load(std::memory_order_relaxed);
  while (!a.compare_exchange_weak(old, old + v, std::memory_order_relaxed)) {
  }
  return a;
}

}  // namespace

void Counter::SetTotal(uint64_t total) {
  uint64_t old = value_.load(std::memory_order_relaxed);
  while (total > old && !value_.compare_exchange_weak(old, total, std::memory_order_relaxed)) {
  }
}

void Gauge::Add(double v) { AddTo(value_, v); }

Histogram::Histogram(std::vector<double> upper_bounds)
    : bounds_(std::move(upper_bounds)), counts_(new std::atomic<uint64_t>[bounds_.size() + 1]) {
  for (std::size_t i = 0; i <= bounds_.size(); ++i) counts_[i] = 0;
}

void Histogram::Observe(double v) {
  std::size_t b = 0;
  while (b < bounds_.size() && v > bounds_[b]) ++b;
  counts_[b].fetch_add(1, std::memory_order_relaxed);
  AddTo(sum_, v);
}

std::vector<uint64_t> Histogram::CumulativeCounts() const {
  std::vector<uint64_t> out(bounds_.size() + 1);
  uint64_t total = 0;
  for (std::size_t i = 0; i <= bounds_.size(); ++i) out[i] = total += counts_[i].load(std::memory_order_relaxed);
  return out;
}

Registry::Family* Registry::FamilyFor(const std::string& name, const std::string& help, Type type) {
  auto [it, added] = families_.try_emplace(name, Family{type, help, {}, {}, {}});
  assert(it->second.type == type && "a metric family keeps its type");
  return it->second.type == type ? &it->second : nullptr;
}

template <typename M, typename... Args>
M* Registry::Get(const std::string& name, const std::string& help, Type type,
                 std::map<Labels, std::unique_ptr<M>> Family::*metrics, const Labels& labels, Args&&... args) {
  MutexLock lock(&mu_);
  Family* f = FamilyFor(name, help, type);
  if (f == nullptr) return nullptr;
  auto& slot = (f->*metrics)[labels];
  if (!slot) slot = std::make_unique<M>(std::forward<Args>(args)...);
  return slot.get();
}

Counter* Registry::GetCounter(const std::string& name, const std::string& help, const Labels& labels) {
  return Get(name, help, Type::kCounter, &Family::counters, labels);
}

Gauge* Registry::GetGauge(const std::string& name, const std::string& help, const Labels& labels) {
  return Get(name, help, Type::kGauge, &Family::gauges, labels);
}

Histogram* Registry::GetHistogram(const std::string& name, const std::string& help, std::vector<double> upper_bounds,
                                  const Labels& labels) {
  return Get(name, help, Type::kHistogram, &Family::histograms, labels, std::move(upper_bounds));
}

void Registry::Remove(const std::string& name, const Labels& labels) {
  MutexLock lock(&mu_);
  const auto it = families_.find(name);
  if (it == families_.end()) return;
  it->second.counters.erase(labels);
  it->second.gauges.erase(labels);
  it->second.histograms.erase(labels);
}

std::string Registry::Text() const {
  MutexLock lock(&mu_);
  std::ostringstream out;
  for (const auto& [name, f] : families_) {
    if (f.counters.empty() && f.gauges.empty() && f.histograms.empty()) continue;
    static const char* kTypes[] = {"counter", "gauge", "histogram"};
    out << "# HELP " << name << " " << f.help << "\n# TYPE " << name << " " << kTypes[static_cast<int>(f.type)] << "\n";
    for (const auto& [labels, c] : f.counters) out << name << LabelText(labels) << " " << c->value() << "\n";
    for (const auto& [labels, g] : f.gauges) out << name << LabelText(labels) << " " << Number(g->value()) << "\n";
    for (const auto& [labels, h] : f.histograms) {
      const std::vector<uint64_t> counts = h->CumulativeCounts();
      for (std::size_t i = 0; i < counts.size(); ++i) {
        const std::string le = i < h->upper_bounds().size() ? Number(h->upper_bounds()[i]) : "+Inf";
        out << name << "_bucket" << LabelText(labels, "le=\"" + le + "\"") << " " << counts[i] << "\n";
      }
      out << name << "_sum" << LabelText(labels) << " " << Number(h->sum()) << "\n";
      out << name << "_count" << LabelText(labels) << " " << counts.back() << "\n";
    }
  }
  return out.str();
}

}  // namespace cfsnav::metrics
