// libFuzzer harness for the glTF reader (.glb and .gltf bytes); see feed.hpp. Run with 'make fuzz'.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "feed.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gmi::fuzz::feed_gltf(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
