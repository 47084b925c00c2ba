// Fuzz target: the simulator's scene YAML reader (sceneFromYamlText) on arbitrary text.
// Promise checked: the text is read or refused with FileError / InputError, nothing else escapes.
#include <string>

#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::allowRefusal([&] { io::sceneFromYamlText(text, "fuzz"); });
  return 0;
}
