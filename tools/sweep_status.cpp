// `clogsim sweep --status DIR`: how far every realization of a sweep has got, read from its run
// folder (summary.json is rewritten every simulated second of the discharge, checkpoint.cbor kept
// while an event-driven run is unfinished), as a Markdown table, with what the rest costs at the
// pace so far. Reads only: safe beside a running sweep.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include "tools/sweep.hpp"

namespace clogsim {

namespace fs = std::filesystem;

namespace {

std::string number(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

const char* to_string(Progress p) {
  switch (p) {
    case Progress::kDone:
      return "done";
    case Progress::kPartialResumable:
      return "partial, resumable";
    case Progress::kPartialRedo:
      return "partial, to redo";
    case Progress::kStarting:
      return "starting or settling";
    case Progress::kNotStarted:
      return "not started";
    case Progress::kOtherSettings:
      return "other settings";
    case Progress::kUnreadable:
      return "summary unreadable";
  }
  return "?";
}

std::vector<RealizationStatus> sweep_status(const SweepPlan& plan, const fs::path& dir) {
  const double duration = plan.settings_json()["run"]["duration"].get<double>();
  std::vector<RealizationStatus> rows;
  for (const SweepItem& item : plan.items()) {
    RealizationStatus s;
    s.name = item.name;
    s.duration = duration;
    std::string why;
    const RunState state = run_state(plan, item, dir, &why);
    const fs::path run = dir / "runs" / item.name;
    if (state == RunState::kMismatch) {
      s.progress = Progress::kOtherSettings;
      s.why = why;
    } else if (state == RunState::kMissing) {
      s.progress = Progress::kNotStarted;
    } else {
      try {
        const auto j = nlohmann::json::parse(read_text_file(run / "summary.json"));
        s.reached = j.at("duration").get<double>();
        s.exits_original = j.at("exits_original").get<long>();
        s.exits_added = j.at("exits_added").get<long>();
        s.q = j.at("Q").get<double>();
        s.q_tilde = j.at("Q_tilde").get<double>();
        s.arches = j.at("arches_removed").get<long>();
        s.wall = j.at("wall_seconds").get<double>();
        if (const long long n = event_count(j); n >= 0) s.events = double(n);
        if (j.contains("counters") && j["counters"].contains("energy_gains"))
          s.energy_gains = j["counters"]["energy_gains"].get<long long>();
        try {  // (on its own: a bad record of builds must not hide the progress)
          if (j.contains("builds")) s.builds = j["builds"].get<std::vector<std::string>>();
        } catch (const std::exception&) {
          s.builds = {"(unreadable)"};
        }
      } catch (const std::exception& e) {
        s.reached = std::numeric_limits<double>::quiet_NaN();
        // None before the first second of discharge; one that is there but cannot be read is
        // another matter (it was shown as "starting or settling").
        if (fs::exists(run / "summary.json")) s.why = std::string("summary.json: ") + e.what();
      }
      if (!s.why.empty())
        s.progress = Progress::kUnreadable;
      else if (state == RunState::kComplete)
        s.progress = Progress::kDone;
      else if (!std::isfinite(s.reached))  // no summary before the first second of discharge
        s.progress = Progress::kStarting;
      else
        s.progress = fs::exists(run / "checkpoint.cbor") ? Progress::kPartialResumable
                                                         : Progress::kPartialRedo;
    }
    rows.push_back(s);
  }
  return rows;
}

namespace {

/// The cell (engine, r, chi) of a realization: its name without the trailing "_<index>".
std::string cell_of(const std::string& name) {
  return name.substr(0, name.rfind('_'));
}

}  // namespace

double remaining_core_seconds(const std::vector<RealizationStatus>& rows) {
  // The pace (wall seconds per simulated second, the settling included) of a cell: the mean over
  // its finished realizations, or if none has finished, over its partial ones (early on biased
  // high by the settling); a cell with neither takes the pace of the whole sweep, found the same
  // way. Per cell, since the engines' paces differ a hundredfold and the mixtures' several times.
  struct Pace {
    double sum[2] = {0.0, 0.0};
    int count[2] = {0, 0};
    double value() const {
      const int k = count[1] > 0 ? 1 : 0;
      return count[k] > 0 ? sum[k] / count[k] : std::numeric_limits<double>::quiet_NaN();
    }
  };
  Pace all;
  std::map<std::string, Pace> by_cell;
  for (const auto& r : rows)
    if (std::isfinite(r.reached) && r.reached > 0.0 && std::isfinite(r.wall)) {
      const int done = r.progress == Progress::kDone;
      for (Pace* p : {&all, &by_cell[cell_of(r.name)]}) {
        p->sum[done] += r.wall / r.reached;
        ++p->count[done];
      }
    }
  if (!std::isfinite(all.value())) return std::numeric_limits<double>::quiet_NaN();
  double rest = 0.0;
  for (const auto& r : rows) {
    if (r.progress == Progress::kDone) continue;
    const auto cell = by_cell.find(cell_of(r.name));
    const double pace = cell != by_cell.end() ? cell->second.value() : all.value();
    const bool resumes = r.progress == Progress::kPartialResumable && r.reached > 0.0;
    rest += pace * (resumes ? r.duration - r.reached : r.duration);
  }
  return rest;
}

std::string status_table(const std::vector<RealizationStatus>& rows) {
  std::string out =
      "| realization | state | reached [s] | exits (original + added) | Q so far [1/s] | "
      "Q_tilde so far [1/s] | arches removed | wall [s] | events |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  std::size_t done = 0;
  double wall = 0.0;
  for (const auto& r : rows) {
    done += r.progress == Progress::kDone;
    if (std::isfinite(r.wall)) wall += r.wall;
    const std::string exits = r.exits_original < 0 ? "-"
                                                   : std::to_string(r.exits_original) + " + " +
                                                         std::to_string(r.exits_added);
    const std::string state =
        to_string(r.progress) + std::string(r.why.empty() ? "" : ": " + r.why);
    out += "| " + r.name + " | " + state + " | " + number(r.reached, "%.1f") + " of " +
           number(r.duration, "%g") + " | " + exits + " | " + number(r.q, "%.3f") + " | " +
           number(r.q_tilde, "%.3f") + " | " +
           (r.arches < 0 ? std::string("-") : std::to_string(r.arches)) + " | " +
           number(r.wall, "%.0f") + " | " + number(r.events, "%.3g") + " |\n";
  }
  const double rest = remaining_core_seconds(rows);
  out += "\n" + std::to_string(done) + " of " + std::to_string(rows.size()) +
         " realizations done; " + number(wall, "%.0f") +
         " wall seconds spent on them (over every process that ran them)";
  if (done < rows.size())
    out += "; the rest needs about " + number(rest / 3600.0, "%.3g") +
           " core-hours at the pace so far (the mean wall time per simulated second of the "
           "finished realizations of the same engine, r and chi, or of its partial ones if none "
           "has finished)";
  out += ".\n";
  // The energy audit, where the summaries have it: a flagged collision is an engine defect.
  int audited = 0;
  std::string flagged;
  for (const auto& r : rows) {
    if (r.energy_gains < 0) continue;
    ++audited;
    if (r.energy_gains > 0)
      flagged +=
          (flagged.empty() ? "" : ", ") + r.name + " (" + std::to_string(r.energy_gains) + ")";
  }
  if (audited > 0)
    out += "Energy audit (summary.json counters \"energy_gains\"), in the " +
           std::to_string(audited) +
           (audited == 1 ? " realization that records it: " : " realizations that record it: ") +
           (flagged.empty() ? std::string("no collision added energy")
                            : "collisions that added energy in " + flagged + ": an engine defect") +
           ".\n";
  // Which code ran them: realizations grouped by their sequence of builds. One continued by
  // another build is reproducible only by the same builds over the same spans, and is named.
  std::map<std::string, std::vector<std::string>> by_builds;
  for (const auto& r : rows) {
    if (r.progress == Progress::kNotStarted || r.progress == Progress::kOtherSettings ||
        r.progress == Progress::kStarting || r.progress == Progress::kUnreadable)  // (no summary)
      continue;
    std::string seq;
    for (const auto& b : r.builds) seq += (seq.empty() ? "" : " then ") + b;
    by_builds[r.builds.empty() ? std::string("not recorded (older binaries)") : seq].push_back(
        r.name);
  }
  if (!by_builds.empty()) {
    out += "Builds (summary.json \"builds\"):";
    std::string sep = " ";
    for (const auto& [seq, names] : by_builds) {
      out += sep + seq + " in " + std::to_string(names.size());
      if (seq.find(" then ") != std::string::npos) {
        out += " (continued by another build:";
        for (const auto& n : names) out += " " + n;
        out += ")";
      }
      sep = "; ";
    }
    out += ".\n";
  }
  return out;
}

}  // namespace clogsim
