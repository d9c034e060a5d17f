#pragma once
#include <string>

namespace design {
/// The toolkit's semantic version, e.g. "0.1.0".
std::string Version();
/// The git revision the library was configured from ("unknown" outside a checkout).
std::string GitRevision();
}  // namespace design
