// The RigNet reader (io/rignet_reader.h): the input is the .obj, a line "----rig----",
// then the _rig.txt (without the line, the whole input is the .obj and the rig is empty).
#include <string>

#include "fuzz_target.h"
#include "io/rignet_reader.h"

CHARMIX_FUZZ_TARGET({
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::string sep = "----rig----\n";
  const size_t at = in.find(sep);
  const std::string obj = at == std::string::npos ? in : in.substr(0, at);
  const std::string rig = at == std::string::npos ? std::string() : in.substr(at + sep.size());
  charmix::fuzz::writeInput("in_rig.txt", reinterpret_cast<const uint8_t*>(rig.data()), rig.size());
  charmix::readRignetCharacter(charmix::fuzz::writeInput(
      "in.obj", reinterpret_cast<const uint8_t*>(obj.data()), obj.size()));
})
