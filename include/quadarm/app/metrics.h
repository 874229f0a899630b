#pragma once
// The run metrics: one JSON object with stable keys, SI units in the names. The catalogue below is
// the one list of keys; docs/metrics.md explains each, and scenario `expect` blocks may only name
// keys from it.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace quadarm::app {

// What a metric's value is, and so what an `expect` may say about it: a number takes max, min or
// equals; a boolean takes true or false; a text (the scenario's name, the fall reason) describes
// the run and is not expectable.
enum class MetricType { Number, Boolean, Text };

struct MetricInfo {
  const char* key;
  MetricType type;
  const char* meaning;
};

const std::vector<MetricInfo>& metricCatalogue();
const MetricInfo* findMetric(const std::string& key);

// Ordered so the file reads top-down in the catalogue's order.
using Metrics = nlohmann::ordered_json;

// Median, 99th percentile and maximum of a sample (sorted copy; empty gives zeros).
struct Percentiles {
  double median = 0.0;
  double p99 = 0.0;
  double p999 = 0.0;
  double max = 0.0;
};
Percentiles percentiles(std::vector<double> samples);

// This thread's CPU time (us): what a piece of code cost, whatever else the machine runs (a
// preempted thread's wait is not counted, as far as the kernel can tell).
double threadCpuTime_us();

}  // namespace quadarm::app
