// libFuzzer entry point for helicam::fuzz::job_file (tests/fuzz/targets.hpp).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  helicam::fuzz::job_file(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
