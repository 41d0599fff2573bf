// The git commit this binary was built from ("<12 hex digits>", "-modified" appended when the
// code differed from it, "unknown" without git), written at every build by cmake/build_id.cmake.
// Recorded in every run's config.ini, summary.json and checkpoint, so that a result names the
// code that produced it, and a realization continued by another binary says so.
#pragma once

namespace clogsim {
const char* build_id();
}
