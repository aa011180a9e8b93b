#pragma once
// The version of this build: the project's version and the git description of the tree it was
// built from, "0.1.0+g961d76c" ("-dirty" when the tree had changes), or "0.1.0" outside a git
// checkout. Written at build time (cmake/build_version.cmake); what `--version` prints, and what
// recordings, summary.json and MCAP files carry.

namespace cdhm::io {

const char* buildVersion();

}  // namespace cdhm::io
