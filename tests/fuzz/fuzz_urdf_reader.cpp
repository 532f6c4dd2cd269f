// libFuzzer harness: arbitrary bytes as a URDF, through the text checks, tinyxml, urdfdom, the
// value checks and the robot parameters (m, J, r, b).
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/urdf_reader.h"
#include "model/diff_drive_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  auto robot = tocsim::io::ParseUrdf(xml, "fuzz.urdf");
  if (robot) (void)tocsim::model::DeriveParams(*robot);
  return 0;
}
