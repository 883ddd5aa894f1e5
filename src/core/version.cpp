// Library version string of the pgmorl core.
#include "pgmorl/version.h"

namespace pgmorl {
const char* version() { return "0.1.0"; }
}  // namespace pgmorl
