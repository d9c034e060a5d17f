// The MPI backend of a build without MPI (DESIGN_WITH_MPI=OFF or MPI not found): it reports
// itself unavailable, and `design` refuses to run under mpirun rather than run N copies.

#include "design/parallel/process_group.h"

namespace design::parallel {

bool MpiAvailable() { return false; }

std::unique_ptr<ProcessGroup> OpenMpiWorld(int*, char***, std::string* error) {
  if (error) {
    *error =
        "this design was built without MPI (configure with -DDESIGN_WITH_MPI=ON and "
        "libopenmpi-dev installed)";
  }
  return nullptr;
}

}  // namespace design::parallel
