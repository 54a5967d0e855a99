// The pose.json reader (io/pose_json.h) on arbitrary bytes.
#include "fuzz_target.h"
#include "io/pose_json.h"

CHARMIX_FUZZ_TARGET({ charmix::readPoseJson(charmix::fuzz::writeInput("pose.json", data, size)); })
