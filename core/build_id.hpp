// The code this binary was built from: the last git commit that changed it ("<12 hex digits>",
// with "-modified-<8 hex>" when the code differed from that commit, "unknown" without git),
// looked up at every build by cmake/build_id.cmake. Recorded in every run's config.ini,
// summary.json and checkpoint, so that a result names the code that produced it, and a
// realization continued by another binary says so.
#pragma once

namespace clogsim {
const char* build_id();
}
