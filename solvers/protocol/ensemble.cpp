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
// mean would hide one collapse among rigid samples), and next_switch_tol.
std::vector<std::string> averaged_columns() {
  std::vector<std::string> c;
  for (const auto& name : cycle_columns())
    if (name != "level" && name != "branch" && name != "min_stress_ratio" &&
        name != "next_switch_tol")  // a solver setting, not a measured quantity
      c.push_back(name);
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

namespace {

// The sample numbers K of the sample-K folders in dir, increasing.
std::vector<int> sample_numbers(const fs::path& dir) {
  std::vector<int> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || name.rfind("sample-", 0) != 0) continue;
    const std::string num = name.substr(7);
    if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos) continue;
    found.push_back(std::stoi(num));
  }
  std::sort(found.begin(), found.end());
  return found;
}

// The prepared state's report of a sample folder into `prep` (per quantity); false when
// the folder has no equilibrium state yet.
bool add_prepared(const fs::path& sample, std::map<std::string, std::vector<double>>& prep) {
  const fs::path pj = sample / "prepare.json";
  if (!fs::exists(pj)) return false;
  const nlohmann::json j = read_json_file(pj.string());
  // Only equilibrium states count (a sample still preparing writes "running" records,
  // an unfinished one another termination); records without one are of old builds.
  if (!j.is_object() || j.value("termination", nlohmann::json("converged")) != "converged")
    return false;
  const nlohmann::json& r = j.contains("report") ? j["report"] : j;
  for (const auto& k : prepare_stat_keys())
    if (r.contains(k) && r[k].is_number()) prep[k].push_back(r[k].get<double>());
  return true;
}

bool cycle_complete(const fs::path& sample) {
  const fs::path summary = sample / "summary.json";
  if (!fs::exists(summary)) return false;
  try {  // a summary being rewritten by a running sample: not complete yet
    // Not an object, or "complete" not true (a hand-edited or foreign file): not complete.
    const nlohmann::json j = read_json_file(summary.string());
    return j.is_object() && j.value("complete", nlohmann::json(false)) == true;
  } catch (const InputError&) {
    return false;
  }
}

// Per level, the values of the averaged columns over the samples that finished it.
class LevelStatistics {
 public:
  LevelStatistics() : cols_(cycle_columns()), avg_(averaged_columns()) {}

  // The rows of sample s; InputError when they disagree with another sample's levels.
  void add(int s, const std::vector<std::vector<std::string>>& rows) {
    for (const auto& f : rows) {
      Level& l = level(s, f);
      for (std::size_t c = 0; c < avg_.size(); ++c) {
        const std::string& v = f[column(avg_[c])];
        // Empty: a cost column of a table from before they existed (not recorded).
        if (!v.empty()) l.values[c].push_back(std::strtod(v.c_str(), nullptr));
      }
      const std::string& m = f[column("min_stress_ratio")];
      if (!m.empty() && std::strtod(m.c_str(), nullptr) < kCollapseStressRatio) ++l.collapses;
    }
  }

  int size() const { return static_cast<int>(levels_.size()); }

  // mean.csv: level, branch, pressure, samples, X_mean and X_sd per column, collapses.
  std::string table() const {
    std::string text;
    for (const auto& c : ensemble_mean_columns()) text += (text.empty() ? "" : ",") + c;
    text += "\n";
    for (const auto& [k, l] : levels_) {
      text += std::to_string(k) + "," + l.branch + "," + l.pressure_text + "," +
              std::to_string(l.values[0].size());
      for (const auto& v : l.values) {
        const Stat st = mean_sd(v);
        text += "," + fmt(st.mean) + "," + fmt(st.sd);
      }
      text += "," + std::to_string(l.collapses) + "\n";
    }
    return text;
  }

 private:
  struct Level {
    std::string branch, pressure_text;
    double pressure = 0;
    int first_sample = 0;
    std::vector<std::vector<double>> values;  // per averaged column
    int collapses = 0;
  };

  int column(const std::string& n) const {
    return static_cast<int>(std::find(cols_.begin(), cols_.end(), n) - cols_.begin());
  }

  // The level of row f of sample s, created at its first sample.
  Level& level(int s, const std::vector<std::string>& f) {
    const int k = std::atoi(f[0].c_str());
    const std::string& text = f[column("pressure")];
    const double p = std::strtod(text.c_str(), nullptr);
    auto it = levels_.find(k);
    if (it == levels_.end()) {
      Level l;
      l.branch = f[1];
      l.pressure = p;
      l.pressure_text = text;
      l.first_sample = s;
      l.values.resize(avg_.size());
      return levels_.emplace(k, std::move(l)).first->second;
    }
    Level& l = it->second;
    if (l.branch != f[1] || std::fabs(l.pressure - p) > 1e-9 * l.pressure)
      throw InputError("samples " + std::to_string(l.first_sample) + " and " + std::to_string(s) +
                       " disagree on level " + std::to_string(k) + " (" + l.branch + " " +
                       l.pressure_text + " Pa vs " + f[1] + " " + text +
                       " Pa): not one series; aggregate them apart");
    return l;
  }

  const std::vector<std::string> cols_, avg_;
  std::map<int, Level> levels_;
};

// prepare-mean.csv: samples, then X_mean and X_sd per prepared quantity.
std::string prepare_table(int prepared, std::map<std::string, std::vector<double>>& prep) {
  std::string head = "samples", row = std::to_string(prepared);
  for (const auto& k : prepare_stat_keys()) {
    head += "," + k + "_mean," + k + "_sd";
    const Stat st = mean_sd(prep[k]);
    row += "," + fmt(st.mean) + "," + fmt(st.sd);
  }
  return head + "\n" + row + "\n";
}

}  // namespace

EnsembleAggregate aggregate_ensemble(const std::string& dir_name) {
  const fs::path dir(dir_name);
  if (!fs::is_directory(dir)) throw InputError("ensemble directory " + dir_name + " does not exist");
  EnsembleAggregate agg;
  LevelStatistics levels;
  std::map<std::string, std::vector<double>> prep;
  for (int s : sample_numbers(dir)) {
    const fs::path sample = dir / sample_dir_name(s);
    if (add_prepared(sample, prep)) ++agg.prepared;
    const fs::path csv = sample / "cycle.csv";
    if (!fs::exists(csv)) continue;
    const auto rows = read_cycle_table(csv.string());
    agg.samples.push_back(s);
    if (cycle_complete(sample)) agg.complete.push_back(s);
    levels.add(s, rows);
  }
  if (agg.samples.empty() && agg.prepared == 0)
    throw InputError(dir_name + " holds no sample folder (sample-K/) with a cycle table or "
                     "a prepare.json");
  agg.levels = levels.size();
  write_text_atomic((dir / "mean.csv").string(), levels.table());
  write_text_atomic((dir / "prepare-mean.csv").string(), prepare_table(agg.prepared, prep));
  return agg;
}

}  // namespace granpack
