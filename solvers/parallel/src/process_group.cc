// What every build has, with or without the MPI backend: polling receives and broadcast on top
// of ProcessGroup, and the launcher detection `design` uses to decide whether to start MPI.

#include "design/parallel/process_group.h"

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

namespace design::parallel {

namespace {

int EnvInt(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return (end != nullptr && *end == '\0' && n > 0 && n < (1L << 24)) ? static_cast<int>(n) : 0;
}

}  // namespace

std::string ReceiveWaiting(ProcessGroup& group, int tag, int* from) {
  // Start with short naps (a reply to a request is usually microseconds away), back off to 1 ms
  // for long waits (a rank waiting for the others to finish a sweep).
  auto nap = std::chrono::microseconds(20);
  int sender = -1, got = -1;
  std::string bytes;
  while (!group.TryReceive(tag, &sender, &got, &bytes)) {
    std::this_thread::sleep_for(nap);
    if (nap < std::chrono::microseconds(1000)) nap *= 2;
  }
  if (from) *from = sender;
  return bytes;
}

void Broadcast(ProcessGroup& group, int root, int tag, std::string* bytes) {
  if (group.size() == 1) return;
  if (group.rank() == root) {
    for (int r = 0; r < group.size(); ++r) {
      if (r != root) group.Send(r, tag, *bytes);
    }
  } else {
    *bytes = ReceiveWaiting(group, tag);
  }
}

int LaunchedProcesses() {
  if (const int n = EnvInt("OMPI_COMM_WORLD_SIZE")) return n;
  if (const int n = EnvInt("PMI_SIZE")) return n;
  if (std::getenv("PMIX_RANK") != nullptr) {
    if (const int n = EnvInt("SLURM_NTASKS")) return n;
  }
  return 0;
}

}  // namespace design::parallel
