// The unified.json reader (io/unified_json.h) on arbitrary bytes.
#include "fuzz_target.h"
#include "io/unified_json.h"

CHARMIX_FUZZ_TARGET({ charmix::readUnifiedJson(charmix::fuzz::writeInput("unified.json", data, size)); })
