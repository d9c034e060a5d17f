// The MPI backend: MPI_COMM_WORLD of an mpirun/srun job. mpi.h stays in this file.

#include <mpi.h>

#include <cstdlib>
#include <string>

#include "design/parallel/process_group.h"

namespace design::parallel {

namespace {

class MpiWorld final : public ProcessGroup {
 public:
  MpiWorld(int rank, int size) : rank_(rank), size_(size) {}
  ~MpiWorld() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string backend() const override { return "mpi"; }
  void Send(int to, int tag, const std::string& bytes) override {
    // MPI counts are int: the largest message the engine sends is a sweep's result table
    // (points × columns doubles), far below 2 GB for any grid a journal can hold.
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
  }
  bool TryReceive(int tag, int* from, int* tag_received, std::string* bytes) override {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, tag < 0 ? MPI_ANY_TAG : tag, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return false;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    bytes->resize(static_cast<std::size_t>(count));
    MPI_Recv(bytes->data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (from) *from = status.MPI_SOURCE;
    if (tag_received) *tag_received = status.MPI_TAG;
    return true;
  }
  [[noreturn]] void Abort(int code) override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();  // MPI_Abort does not return; the compiler does not know that
  }

 private:
  int rank_;
  int size_;
};

}  // namespace

bool MpiAvailable() { return true; }

std::unique_ptr<ProcessGroup> OpenMpiWorld(int* argc, char*** argv, std::string* error) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) {
    if (error) *error = "MPI is already initialised in this process";
    return nullptr;
  }
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    if (error) *error = "MPI_Init_thread failed";
    return nullptr;
  }
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    if (error) *error = "the MPI library does not support MPI_THREAD_FUNNELED";
    return nullptr;
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return std::make_unique<MpiWorld>(rank, size);
}

}  // namespace design::parallel
