// MoveIt .scene text import, and the export of what it parsed reading back the same.

#include "fuzz_support.hpp"
#include "world/scene_text.hpp"

using namespace porthos;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::expect_only_errors([&] {
    const auto scene = world::parse_scene_text(std::string(fuzz::text(data, size)));
    const auto text = world::write_scene_text(scene.name.empty() ? "s" : scene.name, scene.objects);
    const auto again = world::parse_scene_text(text);
    if (again.objects.size() != scene.objects.size()) std::abort();
  });
  return 0;
}
