// `clogsim sweep` under MPI (mpirun -np P clogsim sweep CONFIG --out DIR): dynamic work
// sharing, because realizations differ in length (clogs, engines, size ratios).
//
// Every rank reads the sweep config and builds the same plan. Rank 0 claims DIR (sweep.ini),
// scans the run folders for the realizations still to do, and hands them out one at a time:
// a worker rank sends {index of the realization it finished, its status} (-1 at the start) and
// receives the next index, or -1 to stop. Rank 0 also runs realizations itself, one at a time in
// a second thread (only its main thread calls MPI: MPI_THREAD_FUNNELED; only that thread touches
// Box2D, whose global counters are therefore not shared), so -np P keeps P realizations in
// flight; its main thread sleeps between polls. When all is done rank 0 rebuilds results.csv
// from the run folders, exactly as a local sweep does, so the results do not depend on P.
//
// DIR must be on a file system that every rank sees. A rank that crashes takes the MPI job down
// under mpirun, and under srun with --kill-on-bad-exit=1; without it the other ranks go on, and
// rank 0 waits for the dead rank's result until the job's time limit (it has no way to tell a
// dead rank from a long realization); with it, a worker that stops on a signal of its own (exit
// 130, below) ends the step as well. Re-running the same command resumes it like a local sweep
// (finished realizations are kept).
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "core/settings.hpp"
#include "tools/sweep.hpp"

namespace fs = std::filesystem;

namespace clogsim {
namespace {
constexpr int kTagResult = 1;  // worker -> rank 0: {finished index or -1, status}
constexpr int kTagWork = 2;    // rank 0 -> worker: index to run, or -1 to stop
}  // namespace

int sweep_mpi(const fs::path& config, const fs::path& dir, int shard_k, int shard_n,
              double log_every) {
  int provided = 0, rank = 0, size = 1;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  // Set-up on every rank; a refusal anywhere stops every rank cleanly.
  std::unique_ptr<SweepPlan> plan;
  std::vector<std::size_t> todo;
  std::size_t slice = 0;
  int failure = 0;
  std::string message;
  try {
    plan = SweepPlan::load(config);
    if (rank == 0) {
      claim_sweep_dir(*plan, dir);
      for (const auto& w : plan->warnings())
        std::fprintf(stderr, "clogsim sweep: warning: %s\n", w.c_str());
      todo = pending_items(*plan, dir, shard_k, shard_n, &slice);
    }
  } catch (const SettingsError& e) {
    failure = 2;
    message = e.what();
  } catch (const std::exception& e) {
    failure = 1;
    message = e.what();
  }
  int worst = 0;
  MPI_Allreduce(&failure, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != 0) {
    MPI_Finalize();
    if (rank == 0 && failure == 2) throw SettingsError(message);
    if (failure != 0) std::fprintf(stderr, "clogsim sweep (rank %d): %s\n", rank, message.c_str());
    return worst;
  }
  SweepSignals signals;
  std::atomic<bool>& stop = sweep_stop_flag();

  if (rank != 0) {
    // {item or -1, its status, 1 if this rank has stopped}: a worker stopped by a signal of its
    // own (a node going down) takes no more work, instead of turning every item it would be given
    // into an interrupted one.
    long long msg[3] = {-1, 0, 0};
    for (;;) {
      msg[2] = stop ? 1 : 0;
      MPI_Send(msg, 3, MPI_LONG_LONG, 0, kTagResult, MPI_COMM_WORLD);
      if (msg[2] != 0) break;
      long long work = -1;
      MPI_Recv(&work, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (work < 0) break;
      msg[0] = work;
      msg[1] = run_sweep_item(*plan, plan->items()[std::size_t(work)], dir, &stop);
    }
    MPI_Finalize();
    return stop ? 130 : 0;
  }

  int status = 0;
  try {
    SweepProgress progress(slice, slice - todo.size(), todo.size(), dir, log_every,
                           plan->settings_json()["run"]["duration"].get<double>());
    std::size_t next = 0, bad = 0, left = 0;
    int stopped = 0;  // workers told to stop
    std::thread own;
    std::atomic<int> own_status{-1};
    std::size_t own_item = 0;
    bool own_busy = false;
    auto record = [&](std::size_t index, int st) {
      if (st == kLeftToAnotherProcess)
        ++left;
      else if (st != 0)
        ++bad;
      progress.finished(plan->items()[index], st);
      // current while the job runs, as in sweep_local (shards leave it to --merge)
      if (st == 0 && shard_n == 0) write_results(*plan, dir, false);
    };
    for (;;) {
      if (own_busy && own_status >= 0) {
        own.join();
        own_busy = false;
        record(own_item, own_status);
      }
      if (!own_busy && !stop && next < todo.size()) {
        own_item = todo[next++];
        progress.started(plan->items()[own_item]);
        own_status = -1;
        own_busy = true;
        own = std::thread([&, index = own_item] {
          own_status = run_sweep_item(*plan, plan->items()[index], dir, &stop);
        });
      }
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        long long msg[3];
        MPI_Recv(msg, 3, MPI_LONG_LONG, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        if (msg[0] >= 0) {
          record(std::size_t(msg[0]), int(msg[1]));
        }
        if (msg[2] != 0) {  // that worker stopped by itself and waits for no reply
          ++stopped;
          continue;
        }
        long long work = -1;
        if (!stop && next < todo.size()) {
          work = static_cast<long long>(todo[next++]);
          progress.started(plan->items()[std::size_t(work)]);
        } else {
          ++stopped;
        }
        MPI_Send(&work, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
        continue;
      }
      if (stopped == size - 1 && !own_busy) break;
      progress.redraw();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    progress.end();
    if (shard_n == 0) {
      const auto missing = write_results(*plan, dir, false);
      std::fprintf(
          stderr, "clogsim sweep: %s: %zu rows%s (%d MPI ranks)\n", (dir / "results.csv").c_str(),
          plan->items().size() - missing.size(),
          missing.empty() ? "" : (", " + std::to_string(missing.size()) + " missing").c_str(),
          size);
    } else {
      std::fprintf(stderr,
                   "clogsim sweep: shard %d/%d finished; once every shard is, run "
                   "`clogsim sweep --merge %s`\n",
                   shard_k, shard_n, dir.c_str());
    }
    status = stop ? 130 : bad > 0 ? 1 : left > 0 ? kLeftToAnotherProcess : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clogsim sweep: error: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return status;
}

}  // namespace clogsim
