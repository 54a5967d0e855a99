// The rig.json reader (io/rig_json.h) on arbitrary bytes.
#include "fuzz_target.h"
#include "io/rig_json.h"

CHARMIX_FUZZ_TARGET({ charmix::readRigJson(charmix::fuzz::writeInput("rig.json", data, size)); })
