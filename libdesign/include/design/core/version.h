#pragma once
#include <string>

namespace design {
/// The toolkit's semantic version, e.g. "0.1.0".
std::string Version();
/// The git revision the library was configured from ("unknown" outside a checkout).
std::string GitRevision();
/// The vector instruction sets the library's Eigen kernels were compiled for, e.g.
/// "AVX512, FMA, AVX2, AVX, SSE3, SSE2" (CMake option DESIGN_ARCH).
std::string InstructionSets();
/// The alignment in bytes of Eigen's heap allocations in the library. A program that shares
/// Eigen objects with the library must be compiled with the same (find_package(design) passes
/// the flag on); `EIGEN_MAX_ALIGN_BYTES` in the program's own translation units must equal it.
int EigenMaxAlignBytes();
}  // namespace design
