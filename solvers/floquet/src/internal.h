#pragma once
// Library-internal entry points of the Floquet engine (not installed, not part of the API).

#include <Eigen/Dense>

#include "design/floquet/monodromy.h"

namespace design::floquet::internal {

/// The monodromy over the base period in the internal coordinates of `system` (permuted and
/// balanced, see PreparedSystem::InternalToUser), where AnalyzeFloquet takes eigenvalues: the
/// eigen-solvers are not invariant under the badly scaled units of closed AMB loops. `factors`
/// is used by the exponential methods, `steps` by kRungeKutta4, `dopri` by kDormandPrince54.
MonodromyInfo InternalMonodromy(const PreparedSystem& system, Method method,
                                const ExponentialFactors* factors, int steps,
                                const DormandPrinceOptions& dopri, MonodromyWorkspace* workspace,
                                Eigen::Ref<Eigen::MatrixXd> phi);

}  // namespace design::floquet::internal
