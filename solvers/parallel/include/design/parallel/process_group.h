#pragma once
// A group of cooperating processes (the ranks of an MPI job) behind a small message interface, so
// that no MPI header reaches a public header and the toolkit builds without MPI (Drake's optional
// backend pattern: without MPI, OpenMpiWorld() reports itself unavailable).
//
// There is no global communicator: a group is made once by the program (`design`'s main) and
// handed down explicitly (RunOptions::processes). Only the thread that made the group may call
// it (MPI_THREAD_FUNNELED): the sweep engine talks on the caller's thread while its worker
// threads compute.

#include <memory>
#include <string>

namespace design::parallel {

/// Messages between the ranks of a job. Payloads are bytes; tags are small non-negative ints.
class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  /// This process's rank in [0, size()).
  virtual int rank() const = 0;
  /// Number of processes.
  virtual int size() const = 0;
  /// "mpi" or the name of a test double.
  virtual std::string backend() const = 0;
  /// Sends `bytes` to rank `to` (≠ rank()); returns when `bytes` may be reused.
  virtual void Send(int to, int tag, const std::string& bytes) = 0;
  /// Receives a waiting message with `tag` (any tag when < 0) from any rank, without blocking:
  /// false when none is waiting.
  virtual bool TryReceive(int tag, int* from, int* tag_received, std::string* bytes) = 0;
  /// Ends every process of the job with exit code `code` (MPI_Abort): for a failure one rank
  /// cannot report through the protocol (the others would wait for it forever).
  [[noreturn]] virtual void Abort(int code) = 0;
};

/// Receives the next message with `tag` from any rank, sleeping between polls (an MPI blocking
/// receive spins a core, which on a shared machine is a core taken from the computing ranks).
std::string ReceiveWaiting(ProcessGroup& group, int tag, int* from = nullptr);

/// Root `root` sends `*bytes` to every other rank, which receive it into `*bytes`, by polling
/// receives (see ReceiveWaiting). Every rank must call it at the same point of the program.
void Broadcast(ProcessGroup& group, int root, int tag, std::string* bytes);

/// Processes the environment says an MPI launcher started: OpenMPI's mpirun
/// (OMPI_COMM_WORLD_SIZE), a PMI launcher such as MPICH's or srun --mpi=pmi2 (PMI_SIZE), srun
/// with PMIx (PMIX_RANK set: SLURM_NTASKS). 0 when no launcher started this process.
int LaunchedProcesses();

/// Whether this build has the MPI backend (CMake option DESIGN_WITH_MPI, MPI found).
bool MpiAvailable();

/// The MPI world of this process: initialises MPI (MPI_THREAD_FUNNELED) and finalises it when
/// the group is destroyed. Call at most once per process, from the thread that will talk.
/// Returns null and sets `*error` when the build has no MPI backend or MPI fails to start.
std::unique_ptr<ProcessGroup> OpenMpiWorld(int* argc, char*** argv, std::string* error);

}  // namespace design::parallel
