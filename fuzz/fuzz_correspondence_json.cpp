// The correspondence.json reader (io/correspondence_json.h) on arbitrary bytes.
#include "fuzz_target.h"
#include "io/correspondence_json.h"

CHARMIX_FUZZ_TARGET({ charmix::readCorrespondenceJson(charmix::fuzz::writeInput("correspondence.json", data, size)); })
