#pragma once
/// \file BuildInfo.hpp
/// Version of the source tree (`git describe`) and of the dependencies, captured
/// at build time (cmake/WriteBuildInfo.cmake).

namespace rover {
/// `git describe --always --dirty --tags` of the tree this binary was built from.
const char* gitDescribe();
/// "Eigen 3.4.0, Ceres 2.1.0, ..." as found at configure time.
const char* dependencyVersions();
}  // namespace rover
