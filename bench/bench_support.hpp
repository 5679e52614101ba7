#pragma once
// Shared by the planning benchmarks: summary statistics and OMPL's benchmark log format (read by
// ompl_benchmark_statistics and Planner Arena).

#include <unistd.h>
#include <algorithm>
#include <ctime>
#include <fstream>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace porthos::bench {

inline double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct OmplLog {
  std::string experiment;
  std::string description;
  double time_limit = 0.0;  // s per run
  int runs = 0;
  double total_time = 0.0;  // s spent collecting
  std::string planner_prefix = "geometric_";
  // Per-run properties as "name TYPE" (REAL, BOOLEAN, INTEGER).
  std::vector<std::string> properties;
  // Planner name, and per run one value per property.
  std::vector<std::pair<std::string, std::vector<std::vector<double>>>> planners;
};

inline void write_ompl_log(const std::string& path, const OmplLog& log) {
  std::ofstream out(path);
  char host[256] = "localhost";
  gethostname(host, sizeof(host));
  out << "OMPL version 1.5.2\n"
      << "Experiment " << log.experiment << "\n"
      << "Running on " << host << "\n"
      << "Starting at " << std::time(nullptr) << "\n"
      << "<<<|\n"
      << log.description << "\n|>>>\n"
      << "<<<|\n|>>>\n"
      << "1 is the random seed\n"
      << log.time_limit << " seconds per run\n"
      << "0 MB per run\n"
      << log.runs << " runs per planner\n"
      << log.total_time << " seconds spent to collect the data\n"
      << log.planners.size() << " planners\n";
  for (const auto& [name, runs] : log.planners) {
    out << log.planner_prefix << name << "\n0 common properties\n"
        << log.properties.size() << " properties for each run\n";
    for (const auto& property : log.properties) out << property << "\n";
    out << runs.size() << " runs\n";
    for (const auto& values : runs) {
      for (double v : values) out << v << "; ";
      out << "\n";
    }
    out << ".\n";
  }
}

}  // namespace porthos::bench
