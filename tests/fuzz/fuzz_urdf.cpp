// The URDF importer: arbitrary text must be refused cleanly, never recurse without bound.

#include <stdexcept>

#include "fuzz_support.hpp"
#include "porthos/planning/urdf.hpp"

using namespace porthos;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    planning::robot_model_from_urdf(std::string(fuzz::text(data, size)), {{"arm", {"j1"}}}, "l1");
  } catch (const std::exception&) {
    // Refused: the importer reports problems as exceptions with a message.
  }
  return 0;
}
