#pragma once
// Version of the pgmorl core library.
namespace pgmorl {
const char* version();
}  // namespace pgmorl
