#include "protocol/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "io/json_file.hpp"
#include "model/errors.hpp"
#include "protocol/cycle_run.hpp"

namespace granpack {

namespace fs = std::filesystem;

std::string sample_dir_name(int sample) { return "sample-" + std::to_string(sample); }

namespace {

// Columns of the cycle table averaged over the samples: every numeric one (pressure too,
// whose sd is 0 within one series, so that every quantity has its _mean and _sd) but
// min_stress_ratio, which mean.csv reduces to a count of collapsed samples instead (a
// mean would hide one collapse among rigid samples).
std::vector<std::string> averaged_columns() {
  std::vector<std::string> c;
  for (const auto& name : cycle_columns())
    if (name != "level" && name != "branch" && name != "min_stress_ratio") c.push_back(name);
  return c;
}

struct Stat {
  double mean = 0, sd = 0;
};

Stat mean_sd(const std::vector<double>& v) {
  Stat s;
  if (v.empty()) return {NAN, NAN};
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  if (v.size() < 2) {
    s.sd = NAN;
    return s;
  }
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / (v.size() - 1));
  return s;
}

std::string fmt(double v) { return format_number(v, 12); }

}  // namespace

std::vector<std::string> ensemble_mean_columns() {
  std::vector<std::string> c = {"level", "branch", "pressure", "samples"};
  for (const auto& name : averaged_columns()) {
    c.push_back(name + "_mean");
    c.push_back(name + "_sd");
  }
  c.push_back("collapses");  // samples whose min_stress_ratio < kCollapseStressRatio
  return c;
}

const std::vector<std::string>& prepare_stat_keys() {
  static const std::vector<std::string> keys = {"pressure", "kappa", "phi", "z",  "z_star",
                                                "x0",       "Z2",    "M1",  "M2"};
  return keys;
}

EnsembleAggregate aggregate_ensemble(const std::string& dir_name) {
  const fs::path dir(dir_name);
  if (!fs::is_directory(dir)) throw InputError("ensemble directory " + dir_name + " does not exist");
  std::vector<int> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || name.rfind("sample-", 0) != 0) continue;
    const std::string num = name.substr(7);
    if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos) continue;
    found.push_back(std::stoi(num));
  }
  std::sort(found.begin(), found.end());

  EnsembleAggregate agg;
  const auto cols = cycle_columns();
  const auto avg = averaged_columns();
  auto col_index = [&](const std::string& n) {
    return static_cast<int>(std::find(cols.begin(), cols.end(), n) - cols.begin());
  };
  struct Level {
    std::string branch, pressure_text;
    double pressure = 0;
    int first_sample = 0;
    std::vector<std::vector<double>> values;  // per averaged column
    int collapses = 0;
  };
  std::map<int, Level> levels;
  std::map<std::string, std::vector<double>> prep;

  for (int s : found) {
    const fs::path sd = dir / sample_dir_name(s);
    const fs::path pj = sd / "prepare.json";
    if (fs::exists(pj)) {
      const nlohmann::json j = read_json_file(pj.string());
      // Only equilibrium states count (a sample still preparing writes "running" records,
      // an unfinished one another termination); records without one are of old builds.
      if (j.is_object() && j.value("termination", nlohmann::json("converged")) == "converged") {
        const nlohmann::json& r = j.contains("report") ? j["report"] : j;
        for (const auto& k : prepare_stat_keys())
          if (r.contains(k) && r[k].is_number()) prep[k].push_back(r[k].get<double>());
        ++agg.prepared;
      }
    }
    const fs::path csv = sd / "cycle.csv";
    if (!fs::exists(csv)) continue;
    const auto rows = read_cycle_table(csv.string());
    agg.samples.push_back(s);
    const fs::path summary = sd / "summary.json";
    if (fs::exists(summary)) {
      try {  // a summary being rewritten by a running sample: not complete yet
        // Not an object, or "complete" not true (a hand-edited or foreign file): not complete.
        const nlohmann::json j = read_json_file(summary.string());
        if (j.is_object() && j.value("complete", nlohmann::json(false)) == true) agg.complete.push_back(s);
      } catch (const InputError&) {
      }
    }
    for (const auto& f : rows) {
      const int k = std::atoi(f[0].c_str());
      const double p = std::strtod(f[col_index("pressure")].c_str(), nullptr);
      auto it = levels.find(k);
      if (it == levels.end()) {
        Level l;
        l.branch = f[1];
        l.pressure = p;
        l.pressure_text = f[col_index("pressure")];
        l.first_sample = s;
        l.values.resize(avg.size());
        it = levels.emplace(k, std::move(l)).first;
      } else if (it->second.branch != f[1] ||
                 std::fabs(it->second.pressure - p) > 1e-9 * it->second.pressure) {
        throw InputError("samples " + std::to_string(it->second.first_sample) + " and " +
                         std::to_string(s) + " disagree on level " + std::to_string(k) + " (" +
                         it->second.branch + " " + it->second.pressure_text + " Pa vs " + f[1] +
                         " " + f[col_index("pressure")] +
                         " Pa): not one series; aggregate them apart");
      }
      for (std::size_t c = 0; c < avg.size(); ++c) {
        const std::string& v = f[col_index(avg[c])];
        // Empty: a cost column of a table from before they existed (not recorded).
        if (!v.empty()) it->second.values[c].push_back(std::strtod(v.c_str(), nullptr));
      }
      const std::string& m = f[col_index("min_stress_ratio")];
      if (!m.empty() && std::strtod(m.c_str(), nullptr) < kCollapseStressRatio)
        ++it->second.collapses;
    }
  }
  if (agg.samples.empty() && agg.prepared == 0)
    throw InputError(dir_name + " holds no sample folder (sample-K/) with a cycle table or "
                     "a prepare.json");

  std::string text;
  for (const auto& c : ensemble_mean_columns()) text += (text.empty() ? "" : ",") + c;
  text += "\n";
  for (const auto& [k, l] : levels) {
    text += std::to_string(k) + "," + l.branch + "," + l.pressure_text + "," +
            std::to_string(l.values[0].size());
    for (const auto& v : l.values) {
      const Stat st = mean_sd(v);
      text += "," + fmt(st.mean) + "," + fmt(st.sd);
    }
    text += "," + std::to_string(l.collapses) + "\n";
  }
  agg.levels = static_cast<int>(levels.size());
  write_text_atomic((dir / "mean.csv").string(), text);

  std::string head = "samples", row = std::to_string(agg.prepared);
  for (const auto& k : prepare_stat_keys()) {
    head += "," + k + "_mean," + k + "_sd";
    const Stat st = mean_sd(prep[k]);
    row += "," + fmt(st.mean) + "," + fmt(st.sd);
  }
  write_text_atomic((dir / "prepare-mean.csv").string(), head + "\n" + row + "\n");
  return agg;
}

}  // namespace granpack
