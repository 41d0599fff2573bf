// The progress of `clogsim sweep`: a line redrawn on a terminal (done / total, running, failed,
// ETA), or, in a log, a line every --log-every seconds with how far each running realization has
// got. The ETA comes from the running realizations' own pace of discharge (their summary.json,
// read twice at least: the pace between the readings leaves the settling out).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "tools/sweep.hpp"

namespace fs = std::filesystem;

namespace clogsim {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// A wall time for a log line: seconds below 2 minutes, minutes below 2 hours, hours above.
std::string wall_time(double seconds) {
  char buf[32];
  if (seconds < 120.0)
    std::snprintf(buf, sizeof buf, "~%.0f s", seconds);
  else if (seconds < 7200.0)
    std::snprintf(buf, sizeof buf, "~%.0f min", seconds / 60.0);
  else
    std::snprintf(buf, sizeof buf, "~%.1f h", seconds / 3600.0);
  return buf;
}

}  // namespace

SweepProgress::SweepProgress(std::size_t total, std::size_t already_done, std::size_t to_run,
                             const fs::path& dir, double log_every, double duration)
    : total_(total),
      done_(already_done),
      to_run_(to_run),
      dir_(dir),
      log_every_(log_every),
      duration_(duration),
      tty_(isatty(STDERR_FILENO)),
      start_(now_seconds()),
      last_log_(start_) {
  std::fprintf(stderr, "clogsim sweep: %zu realizations, %zu already done, %zu to run\n", total_,
               done_, to_run_);
}

void SweepProgress::started(const SweepItem& item) {
  running_.insert(item.name);
}

void SweepProgress::finished(const SweepItem& item, int status) {
  running_.erase(item.name);
  first_reading_.erase(item.name);
  std::string what;
  if (status == 0) {
    ++done_;
    ++ran_;
    try {
      const auto s = run_summary(dir_, item.name);
      char buf[128];
      std::snprintf(buf, sizeof buf, "Q=%.4f /s  arches=%ld  wall=%.1f s", s["Q"].get<double>(),
                    s["arches_removed"].get<long>(), s["wall_seconds"].get<double>());
      what = buf;
    } catch (const std::exception&) {
      what = "done";
    }
  } else if (status == kLeftToAnotherProcess) {
    ++left_;
    what = "left to the process running it";
  } else {
    ++failed_;
    what = status == 130  ? "interrupted"
           : status > 128 ? "FAILED: killed by signal " + std::to_string(status - 128)
                          : "FAILED: exit status " + std::to_string(status);
  }
  if (tty_ && status == 0) return;  // the progress line says it
  std::fprintf(stderr, "%sclogsim sweep: [%zu/%zu] %s  %s\n", tty_ ? "\r\033[K" : "", done_, total_,
               item.name.c_str(), what.c_str());
}

void SweepProgress::redraw() {
  const double now = now_seconds();
  const double elapsed = now - start_;
  const std::size_t left = to_run_ - ran_ - failed_ - left_;
  // Every 5 s, in a log too: the running realizations' summaries, so that the pace of each is
  // measured from soon after its discharge begins; the terminal line's ETA from those paces,
  // else from the time per finished realization.
  if (now - last_eta_read_ >= 5.0) {
    last_eta_read_ = now;
    eta_ = eta_from_running(running_paces(), left - std::min(left, running_.size()), duration_);
  }
  if (!tty_) {
    if (log_every_ > 0.0 && now - last_log_ >= log_every_) log_running();
    return;
  }
  char eta[32] = "?";
  if (std::isfinite(eta_))
    std::snprintf(eta, sizeof eta, "%s", wall_time(eta_).c_str());
  else if (ran_ > 0)
    std::snprintf(eta, sizeof eta, "%.0f s", elapsed * double(left) / double(ran_));
  std::fprintf(stderr, "\r\033[Ksweep: %zu/%zu done  %zu running  %zu failed  %.0f s  ETA %s",
               done_, total_, running_.size(), failed_, elapsed, eta);
  std::fflush(stderr);
}

double discharge_pace(const SummaryReading& first, const SummaryReading& now) {
  if (!(now.t > first.t)) return std::numeric_limits<double>::quiet_NaN();
  return (now.wall - first.wall) / (now.t - first.t);
}

double eta_from_running(const std::vector<RunningPace>& running, std::size_t waiting,
                        double duration) {
  double pace_sum = 0.0;
  int paced = 0;
  for (const auto& r : running)
    if (std::isfinite(r.pace)) pace_sum += r.pace, ++paced;
  if (paced == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mean_pace = pace_sum / paced;
  double longest = 0.0, total = double(waiting) * mean_pace * duration;
  for (const auto& r : running) {
    const double pace = std::isfinite(r.pace) ? r.pace : mean_pace;
    const double left = pace * std::max(0.0, duration - r.t);
    longest = std::max(longest, left);
    total += left;
  }
  return std::max(longest, total / double(std::max<std::size_t>(1, running.size())));
}

RunningPace SweepProgress::pace_of(const std::string& name, const SummaryReading& now) {
  auto [first, fresh] = first_reading_.try_emplace(name, now);
  // A run begun again from an earlier point (from the start, when its checkpoint could not be
  // used) writes smaller times than the summary it found: measure from there.
  if (!fresh && now.t < first->second.t) first->second = now;
  return {now.t, discharge_pace(first->second, now)};
}

std::vector<RunningPace> SweepProgress::running_paces() {
  std::vector<RunningPace> paces;
  for (const auto& name : running_) {
    RunningPace p;  // no summary before the first second of discharge
    try {
      const auto s = run_summary(dir_, name);
      p = pace_of(name, {s["duration"].get<double>(), s["wall_seconds"].get<double>()});
    } catch (const std::exception&) {
    }
    paces.push_back(p);
  }
  return paces;
}

// One line for logs: what is done, and how far each running realization has got (its
// summary.json, rewritten every simulated second of the discharge).
void SweepProgress::log_running() {
  last_log_ = now_seconds();
  std::string line;
  for (const auto& name : running_) {
    std::string at = "starting or settling";  // no summary before the first second of discharge
    try {
      const auto s = run_summary(dir_, name);
      const double t = s["duration"].get<double>();
      const RunningPace p = pace_of(name, {t, s["wall_seconds"].get<double>()});
      char buf[128];
      std::snprintf(buf, sizeof buf, "t = %.0f of %.0f s, %ld exits", t, duration_,
                    s["exits_original"].get<long>() + s["exits_added"].get<long>());
      at = buf;
      // The pace of the discharge since this process first read the summary (not wall / t,
      // which counts the settling), applied to the discharge left.
      if (t < duration_)
        at += std::isfinite(p.pace) ? ", " + wall_time(p.pace * (duration_ - t)) + " left"
                                    : std::string(", pace not yet measured");
    } catch (const std::exception&) {
    }
    line += (line.empty() ? "" : "; ") + name + " (" + at + ")";
  }
  std::fprintf(stderr, "clogsim sweep: %zu/%zu done, %zu failed, %.0f s elapsed; running: %s\n",
               done_, total_, failed_, last_log_ - start_, line.empty() ? "none" : line.c_str());
  std::fflush(stderr);
}

void SweepProgress::end() {
  if (tty_) std::fprintf(stderr, "\n");
  std::fprintf(
      stderr, "clogsim sweep: %zu/%zu done, %zu failed or interrupted, %.1f s%s\n", done_, total_,
      failed_, now_seconds() - start_,
      left_ == 0 ? "" : ("; " + std::to_string(left_) + " left to other processes").c_str());
}

}  // namespace clogsim
