#include "mpi_backend.h"

#include <chrono>
#include <cstdlib>
#include <map>
#include <thread>

#include "interrupt.h"
#include "io/record_json.h"
#include "io/scene_wire.h"

#ifdef MILLOPT_MPI
#include <mpi.h>
#endif

namespace millopt::runner {

namespace {
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

Mpi& Mpi::session() {
  static Mpi mpi;
  return mpi;
}

Mpi::~Mpi() { finish(); }

#ifdef MILLOPT_MPI

namespace {
enum Tag : int { task_tag = 1, result_tag = 2, stop_tag = 3 };

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(MPI_Status& status) {
  int n = 0;
  MPI_Get_count(&status, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

// A worker rank: tasks in, records out, until rank 0 says stop.
int serve() {
  for (;;) {
    // Polled, not MPI_Probe: Open MPI's blocking calls spin, and an idle rank (while rank 0
    // proposes, or beyond the batch) would take a core from the evaluations beside it.
    MPI_Status status;
    int flag = 0;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    const std::string text = receive_text(status);
    if (status.MPI_TAG == stop_tag) return 0;
    const nlohmann::json t = nlohmann::json::parse(text);
    EvaluationTask task;
    task.record = t.at("record").get<study::Record>();
    task.scene = io::scene_from_wire(t.at("scene"));
    task.snapshot_path = t.at("snapshot").get<std::string>();
    const nlohmann::json& c = t.at("checkpoint");
    task.checkpoint = {c.at("path").get<std::string>(), c.at("interval").get<double>(), c.at("study").get<std::string>()};
    const study::Record r = simulate(task);
    send_text(nlohmann::json(r).dump(), 0, result_tag);
  }
}

class MpiBackend : public Backend {
 public:
  explicit MpiBackend(Mpi& mpi) : mpi_(mpi) {
    for (int r = 1; r < mpi.ranks(); ++r) free_.push_back(r);
  }
  int slots() const override { return mpi_.ranks() - 1; }
  void submit(EvaluationTask task) override {
    const int rank = free_.back();
    free_.pop_back();
    const CheckpointSettings& c = task.checkpoint;
    const nlohmann::json t = {{"record", task.record}, {"scene", io::scene_wire_json(task.scene)}, {"snapshot", task.snapshot_path},
                              {"checkpoint", {{"path", c.path}, {"interval", c.interval}, {"study", c.study_hash}}}};
    send_text(t.dump(), rank, task_tag);
    busy_[rank] = task.record;
  }
  std::optional<study::Record> wait(std::chrono::milliseconds timeout) override {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, result_tag, MPI_COMM_WORLD, &flag, &status);
      if (flag) {
        study::Record r = nlohmann::json::parse(receive_text(status)).get<study::Record>();
        busy_.erase(status.MPI_SOURCE);
        free_.push_back(status.MPI_SOURCE);
        return r;
      }
      // Under mpirun a signal means the job is going down (a rank died, walltime, preemption):
      // what runs on the ranks is lost, so say which evaluations and leave while there is time.
      if (InterruptScope::requested() && !busy_.empty()) {
        std::string lost;
        for (const auto& [rank, r] : busy_)
          lost += (lost.empty() ? "" : ", ") + std::to_string(r.index) + " (rank " + std::to_string(rank) + ")";
        throw EvaluationsLost("stopped by a signal (a rank died, or the job was killed): the evaluations in flight are lost: " +
                              lost + "; every finished one is in the journal, and --resume runs the lost ones again");
      }
      if (std::chrono::steady_clock::now() >= until) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::string describe() const override { return std::to_string(mpi_.ranks() - 1) + " MPI worker ranks"; }
  std::string placement(int index) const override {
    for (const auto& [rank, r] : busy_)
      if (r.index == index) return "rank " + std::to_string(rank);
    return "an MPI rank";
  }

 private:
  Mpi& mpi_;
  std::vector<int> free_;
  std::map<int, study::Record> busy_;
};

}  // namespace

bool Mpi::start(int& argc, char**& argv) {
  if (!launched_by_mpi()) return false;
  Mpi& m = session();
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  m.initialised_ = true;
  MPI_Comm_size(MPI_COMM_WORLD, &m.ranks_);
  MPI_Comm_rank(MPI_COMM_WORLD, &m.rank_);
  if (m.rank_ == 0 || m.ranks_ < 2) return false;
  m.worker_code_ = serve();
  m.finish();
  return true;
}

void Mpi::finish() {
  if (!initialised_ || finished_) return;
  finished_ = true;
  if (rank_ == 0)
    for (int r = 1; r < ranks_; ++r) send_text("", r, stop_tag);
  MPI_Finalize();
}

std::unique_ptr<Backend> mpi_backend(Mpi& mpi) { return std::make_unique<MpiBackend>(mpi); }

#else

bool Mpi::start(int&, char**&) {
  if (launched_by_mpi())
    throw std::runtime_error("this millopt was built without MPI (install libopenmpi-dev and rebuild): run it without mpirun, "
                             "with --workers for evaluations in parallel");
  return false;
}
void Mpi::finish() {}
std::unique_ptr<Backend> mpi_backend(Mpi&) { throw std::logic_error("millopt was built without MPI"); }

#endif

}  // namespace millopt::runner
